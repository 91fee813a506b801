# Benchmarks: programs that print numbers (medians with min and max); never tests.

# Viewer frame time: the GLFW window under Xvfb vs the OSMesa offscreen loop, per sample.
add_executable(viewer_headless_bench viewer_headless_bench.cpp)
target_compile_options(viewer_headless_bench PRIVATE ${GP_WARNINGS})
target_link_libraries(viewer_headless_bench PRIVATE gp_render gp_osmesa gp_loader)
if(GP_BUILD_VIEWER)
  add_custom_target(viewer_bench
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_bench.sh $<TARGET_FILE:gltf-preview-view>
            $<TARGET_FILE:viewer_headless_bench> ${CMAKE_SOURCE_DIR}
    DEPENDS gltf-preview-view viewer_headless_bench
    USES_TERMINAL
    COMMENT "Viewer frame time at 1280x720, window vs headless")
  # The same window while a drag (xdotool) orbits the camera all along.
  add_custom_target(viewer_moving_bench
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_moving_bench.sh $<TARGET_FILE:gltf-preview-view> ${CMAKE_SOURCE_DIR}
    DEPENDS gltf-preview-view
    USES_TERMINAL
    COMMENT "Viewer frame time at 1280x720 while the camera moves")
endif()

# Error against run time (docs/error-vs-time.md): the GL path swept over tessellation,
# multisampling, supersampling, size and normal renormalisation, measured against the CPU
# reference. bench/run_sweep.sh runs it and draws the plots.
add_executable(gp_sweep sweep_main.cpp sweep_mesh.cpp)
target_compile_options(gp_sweep PRIVATE ${GP_WARNINGS})
target_include_directories(gp_sweep PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gp_sweep PRIVATE GP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           GP_CLI="$<TARGET_FILE:gltf-preview>")
target_link_libraries(gp_sweep PRIVATE gp_reference_hooks gp_render_hooks gp_osmesa gp_loader)  # per-vertex normals
add_dependencies(gp_sweep gltf-preview)

# Thumbnails at scale (docs/thumbnails.md): what leaving out saves, batch throughput, and the
# peer comparison with f3d. bench/thumbnails_bench.sh and bench/peer_f3d.sh print the numbers.
add_executable(equirect_export equirect_export.cpp)
target_compile_options(equirect_export PRIVATE ${GP_WARNINGS})
target_link_libraries(equirect_export PRIVATE gp_loader)

# PNG encoding, size against time (docs/performance.md): libpng's zlib levels against the
# stb_image_write encoder the product used before (stb is in the benchmark only).
add_executable(png_encode_bench png_encode_bench.cpp)
target_compile_options(png_encode_bench PRIVATE ${GP_WARNINGS})
target_include_directories(png_encode_bench SYSTEM PRIVATE /usr/include/stb)
target_link_libraries(png_encode_bench PRIVATE gp_loader PNG::PNG)

# The ground truth of --shading pbr (docs/error-vs-time.md): the GL pbr path against the CPU
# reference's integral on samples/pbr, and the prefilter's knobs against that error.
# bench/pbr_sweep.sh runs it and draws the plot.
add_executable(gp_pbr_sweep pbr_sweep_main.cpp)
target_compile_options(gp_pbr_sweep PRIVATE ${GP_WARNINGS})
target_compile_definitions(gp_pbr_sweep PRIVATE GP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(gp_pbr_sweep PRIVATE gp_reference gp_render gp_osmesa gp_loader)
# The whole process (bench/whole_process_bench.sh, docs/performance.md): a stand-in for a
# scanned model with five 2048 x 2048 JPEG images, and the floor of the GL stages: an
# OSMesa context that clears and reads back a frame, nothing else.
add_executable(heavy_textures heavy_textures.cpp)
target_compile_options(heavy_textures PRIVATE ${GP_WARNINGS})
target_link_libraries(heavy_textures PRIVATE gp_loader)
add_executable(gl_floor_bench gl_floor_bench.cpp)
target_compile_options(gl_floor_bench PRIVATE ${GP_WARNINGS})
target_link_libraries(gl_floor_bench PRIVATE gp_render gp_osmesa gp_loader)
