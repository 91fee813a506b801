# One line per render test; the baseline is tests/baselines/<name>.png (regenerate with
# `cmake --build build --target update-baselines`, then look at every changed image).
# --ssaa 1 pins the sampling, so that a change of the default does not move these baselines;
# the *_default tests render with the defaults of `render`.
foreach(part 1 2 3 4)
  gp_render_test(worksheet_part${part} samples/worksheet/worksheet.gltf --part ${part} --ssaa 1)
  gp_render_test(nissibeach_part${part} samples/nissibeach/nissibeach.gltf --part ${part} --ssaa 1)
  # EGL (surfaceless or device platform) must agree with OSMesa within the same tolerance.
  gp_render_test_on(egl worksheet_part${part} samples/worksheet/worksheet.gltf --part ${part} --ssaa 1)
  gp_render_test_on(egl nissibeach_part${part} samples/nissibeach/nissibeach.gltf --part ${part} --ssaa 1)
endforeach()
gp_render_test(worksheet_default samples/worksheet/worksheet.gltf)
gp_render_test(nissibeach_default samples/nissibeach/nissibeach.gltf)
gp_render_test(worksheet_auto_camera samples/worksheet/worksheet.gltf --camera auto --size 320x200 --ssaa 1)
gp_render_test(builtin_env_part3 tests/data/builtin/sphere.gltf --part 3 --ssaa 1)
gp_render_test(builtin_env_part1_color tests/data/builtin/sphere.gltf --part 1 --background "#336699" --ssaa 1)
gp_render_test(worksheet_env_dir samples/worksheet/worksheet.gltf --env samples/nissibeach --part 3 --ssaa 1)
gp_render_test(worksheet_env_none samples/worksheet/worksheet.gltf --env none --part 4 --background "#336699" --ssaa 1)
gp_render_test(worksheet_transparent samples/worksheet/worksheet.gltf --part 4 --background none --ssaa 1)
gp_render_test(orientation_part3_front tests/data/orientation/orientation.gltf --part 3 --size 256 --ssaa 1)
# Environments and HDR (docs/environments.md): the procedural sky panorama, exposure and tone
# mapping, --env-rotate, and rough metals against a prefiltered RGBD light (off = mirrors).
# --ssaa 1 pinned: these baselines do not follow a change of the default sampling.
gp_render_test(hdr_sky_part3 samples/hdr/hdr.gltf --env samples/hdr/sky.hdr --part 3 --ssaa 1)
gp_render_test(hdr_sky_neutral samples/hdr/hdr.gltf --env samples/hdr/sky.hdr --part 3 --exposure -1 --tonemap neutral --ssaa 1)
gp_render_test(hdr_sky_rotate90 samples/hdr/hdr.gltf --env samples/hdr/sky.hdr --part 3 --env-rotate 90 --ssaa 1)
# The rough sample's metals are rough: --shading auto would shade them pbr; these baselines
# are the worksheet path's (--roughness is its rough-metal option).
gp_render_test(rough_spheres samples/rough/rough.gltf --shading worksheet --roughness --no-cache --ssaa 1)
gp_render_test(rough_spheres_mirror samples/rough/rough.gltf --shading worksheet --ssaa 1)
# The pbr shading (docs/pbr.md): the generated sample's ten spheres under auto (nine pbr, the
# white mirror metal on the worksheet path), and the worksheet sample forced to pbr.
gp_render_test(pbr_spheres samples/pbr/pbr_spheres.gltf --ssaa 1)
# Real assets (issue 9, tests/data/assets/make_assets.py): KHR_texture_transform, doubleSided,
# BLEND back to front over a transparent background, an orthographic mirror, a file without scenes.
gp_render_test(assets_texture_transform tests/data/assets/texture_transform.gltf --part 3 --size 128 --ssaa 1)
gp_render_test(assets_double_sided tests/data/assets/double_sided.gltf --part 1 --size 128 --ssaa 1)
gp_render_test(assets_alpha_blend tests/data/assets/alpha.gltf --scene 1 --part 3 --background none --size 128 --ssaa 1)
gp_render_test(assets_ortho_camera tests/data/assets/ortho_camera.gltf --part 3 --size 128 --ssaa 1)
gp_render_test(assets_no_scenes tests/data/assets/no_scenes.gltf --part 3 --size 128x64 --ssaa 1)
