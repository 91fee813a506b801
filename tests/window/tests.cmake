# The window app: its CPU-only parts are unit-tested in gp_unit_tests (tests/unit/view_*),
# and its screenshots are compared with headless renders under Xvfb.
target_link_libraries(gp_unit_tests PRIVATE gp_view)

# Exit codes of cli.md that need no display: usage (1), input (2), no display (3).
function(gp_window_exit_test name expect text)
  add_test(NAME window.${name}
    COMMAND ${CMAKE_COMMAND} "-DCMD=${ARGN}" -DEXPECT=${expect} "-DMESSAGE=${text}"
            -P ${CMAKE_CURRENT_LIST_DIR}/window_exit.cmake)
  set_tests_properties(window.${name} PROPERTIES LABELS window)
endfunction()
if(GP_BUILD_VIEWER)
  gp_window_exit_test(usage_unknown_option 1 "unknown option --bogus"
                      $<TARGET_FILE:gltf-preview-view> x.gltf --bogus)
  gp_window_exit_test(usage_resize_needs_frames 1 "--resize needs --frames"
                      $<TARGET_FILE:gltf-preview-view> x.gltf --resize 10x10)
  # A scripted run loads the scene before it opens the window: no display needed for exit 2.
  gp_window_exit_test(missing_scene 2 "no such file"
                      $<TARGET_FILE:gltf-preview-view> ${CMAKE_BINARY_DIR}/missing.gltf --frames 2)
  # --limit is honoured: the scripted load meets it before any window opens.
  gp_window_exit_test(option_limit 2 "over the pixels limit"
                      $<TARGET_FILE:gltf-preview-view> ${CMAKE_SOURCE_DIR}/samples/worksheet/worksheet.gltf
                      --limit pixels=16 --frames 2)
  # The shared options the window has no use for are refused by name (exit 1), not dropped.
  foreach(opt "-o;x.png" "--out-dir;x" "--reference;x.png" "--tolerance;1,1" "-j;2" "--report;x.json"
              "--timeout;5" "--sandbox;on" "--backend;egl" "--renderer;cpu" "--mask;sphere")
    list(GET opt 0 name)
    string(REGEX REPLACE "[^a-z]" "" tag "${name}")
    gp_window_exit_test(refuses_${tag} 1 "${name} is not an option of the window"
                        $<TARGET_FILE:gltf-preview-view> x.gltf ${opt} --frames 2)
  endforeach()
  gp_window_exit_test(no_display 3 "DISPLAY"
                      ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
                      $<TARGET_FILE:gltf-preview-view> ${CMAKE_SOURCE_DIR}/samples/worksheet/worksheet.gltf)
endif()

if(GP_BUILD_VIEWER)
  # --help lists the keys (H prints the same list in the window).
  add_test(NAME window.help_lists_keys COMMAND gltf-preview-view --help)
  set_tests_properties(window.help_lists_keys PROPERTIES LABELS window
    PASS_REGULAR_EXPRESSION "left drag.*right / middle drag.*scroll.*F .*R .*C .*1 2 3 4.*P .*B .*N .*T .*S .*H .*Esc, Q")
endif()

find_program(GP_XVFB_RUN xvfb-run)
if(NOT GP_BUILD_VIEWER)
  message(STATUS "window tests: skipped (GP_BUILD_VIEWER is OFF)")
elseif(NOT GP_XVFB_RUN)
  message(STATUS "window tests: skipped, xvfb-run not found (install the xvfb package)")
else()
  # Each test renders the sample headless and in the window (same camera, size and options,
  # the sampling defaults of `render`), then requires the window's picture at rest to be
  # byte-identical (compare --tolerance 0,0 exits 4 on any difference).
  set(GP_WINDOW_OUT ${CMAKE_BINARY_DIR}/window-out)
  function(gp_window_test name scene)
    # ARGS go to both; VIEW_ARGS only to the window (scripted keys, drops); HEADLESS_ARGS only
    # to the headless render (the options those keys and drops stand for). ALSO_SSAA1 adds
    # window.${name}_ssaa1, the same with --ssaa 1 on both sides.
    # CHANGES: ARGS must change the picture (checked), so that the window cannot pass by
    # ignoring them.
    # FIRST_CYCLE K: the keys of VIEW_ARGS are a cycle of K keys and its repeats (see
    # window_parity.cmake): they upload no geometry or cube, and the repeats nothing.
    cmake_parse_arguments(W "ALSO_SSAA1;CHANGES" "SIZE;RESIZE_FROM;FIRST_CYCLE" "ARGS;VIEW_ARGS;HEADLESS_ARGS" ${ARGN})
    if(W_ALSO_SSAA1)
      set(pass ARGS ${W_ARGS} --ssaa 1 VIEW_ARGS ${W_VIEW_ARGS} HEADLESS_ARGS ${W_HEADLESS_ARGS} SIZE ${W_SIZE})
      if(W_RESIZE_FROM)
        list(APPEND pass RESIZE_FROM ${W_RESIZE_FROM})
      endif()
      gp_window_test(${name}_ssaa1 ${scene} ${pass})
    endif()
    set(view_size ${W_SIZE})
    set(resize "")
    if(W_RESIZE_FROM)
      set(view_size ${W_RESIZE_FROM})
      set(resize --resize ${W_SIZE})
    endif()
    add_test(NAME window.${name}
      COMMAND ${CMAKE_COMMAND}
        -DCLI=$<TARGET_FILE:gltf-preview> -DVIEW=$<TARGET_FILE:gltf-preview-view>
        -DXVFB_RUN=${GP_XVFB_RUN} -DSCENE=${CMAKE_SOURCE_DIR}/${scene}
        -DOUT=${GP_WINDOW_OUT}/${name} -DSIZE=${W_SIZE} -DVIEW_SIZE=${view_size}
        "-DRESIZE=${resize}" "-DARGS=${W_ARGS}" "-DVIEW_ARGS=${W_VIEW_ARGS}"
        "-DHEADLESS_ARGS=${W_HEADLESS_ARGS}" -DCHANGES=${W_CHANGES} "-DFIRST_CYCLE=${W_FIRST_CYCLE}"
        -P ${CMAKE_CURRENT_LIST_DIR}/window_parity.cmake)
    # One Xvfb at a time within a test run: fewer display-number races (see window_parity.cmake).
    set_tests_properties(window.${name} PROPERTIES LABELS window TIMEOUT 180 RESOURCE_LOCK xvfb)
  endfunction()

  gp_window_test(worksheet_parity samples/worksheet/worksheet.gltf SIZE 512x512 ALSO_SSAA1)
  gp_window_test(nissibeach_parity samples/nissibeach/nissibeach.gltf SIZE 512x512 ALSO_SSAA1)
  gp_window_test(worksheet_auto_part2 samples/worksheet/worksheet.gltf SIZE 400x300
                 ARGS --camera auto --part 2)
  # The window opens at another size and is resized before the screenshot: the projection
  # and M_tex must follow the new framebuffer size.
  gp_window_test(nissibeach_resized samples/nissibeach/nissibeach.gltf SIZE 512x512
                 RESIZE_FROM 320x240)
  gp_window_test(worksheet_auto_resized samples/worksheet/worksheet.gltf SIZE 480x320
                 RESIZE_FROM 256x400 ARGS --camera auto --part 3)
  # A broken save keeps the window open; a good save by rename reloads and keeps the camera.
  add_test(NAME window.reload_keeps_camera
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/window_reload.sh ${GP_XVFB_RUN}
            $<TARGET_FILE:gltf-preview-view> $<TARGET_FILE:gltf-preview> ${CMAKE_SOURCE_DIR}
            ${GP_WINDOW_OUT}/reload)
  set_tests_properties(window.reload_keeps_camera PROPERTIES LABELS window TIMEOUT 400 RESOURCE_LOCK xvfb)
  # Real X input (xdotool): a quick drag whose press, motion and release are handled in one
  # poll orbits as far as the same drag spread out; S at rest is the default render exactly.
  # (xdotool is a test package of setup.sh; without it the test fails and says so.)
  add_test(NAME window.quick_drag_orbits
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/window_drag.sh ${GP_XVFB_RUN}
            $<TARGET_FILE:gltf-preview-view> $<TARGET_FILE:gltf-preview> ${CMAKE_SOURCE_DIR}
            ${GP_WINDOW_OUT}/drag)
  set_tests_properties(window.quick_drag_orbits PROPERTIES LABELS window TIMEOUT 400 RESOURCE_LOCK xvfb)
  # Multisampled: the window at rest resolves the samples as the headless readback does.
  gp_window_test(nissibeach_msaa4 samples/nissibeach/nissibeach.gltf SIZE 300x300 ARGS --msaa 4 ALSO_SSAA1)
  # The bump-mapped sphere at 320 x 320, where one sample per pixel is visibly not `render`.
  gp_window_test(worksheet_bump_320 samples/worksheet/worksheet.gltf SIZE 320x320 ALSO_SSAA1)
  # Keys and drops through the window's own handlers, against the options they stand for.
  gp_window_test(keys_part2 samples/worksheet/worksheet.gltf SIZE 320x320
                 VIEW_ARGS --keys 2 HEADLESS_ARGS --part 2)
  gp_window_test(keys_bump_off samples/nissibeach/nissibeach.gltf SIZE 320x320
                 VIEW_ARGS --keys N HEADLESS_ARGS --part 3)
  gp_window_test(keys_background_off samples/worksheet/worksheet.gltf SIZE 320x320
                 VIEW_ARGS --keys B HEADLESS_ARGS --background "#000000")
  gp_window_test(keys_tangent_uv samples/worksheet/worksheet.gltf SIZE 320x320
                 VIEW_ARGS --keys TT HEADLESS_ARGS --tangent-frame uv)
  # Every settings key twice round (1-4, B, N, T, P), then T T B: the window reconfigures the
  # renderer without uploading the geometry or the cube again, the second round uploads
  # nothing, and the picture is the fresh render of the settings it ends with.
  gp_window_test(keys_keep_uploads samples/worksheet/worksheet.gltf SIZE 256x256 FIRST_CYCLE 15
                 VIEW_ARGS --keys 1234BBNNTTTTPPP1234BBNNTTTTPPPTTB
                 HEADLESS_ARGS --shading worksheet --tangent-frame uv --background "#000000")
  gp_window_test(keys_cycle_to_auto samples/worksheet/worksheet.gltf SIZE 400x300
                 VIEW_ARGS --keys C HEADLESS_ARGS --camera auto)
  # F moves the glTF camera (to the auto camera's distance), R must bring its own pose back.
  gp_window_test(keys_frame_reset samples/worksheet/worksheet.gltf SIZE 320x320
                 VIEW_ARGS --keys FR)
  # Every shared option the window honours changes its picture as it changes render's.
  gp_window_test(option_exposure_tonemap samples/worksheet/worksheet.gltf SIZE 256x256 CHANGES
                 ARGS --exposure 1 --tonemap neutral)
  gp_window_test(option_exposure_down samples/nissibeach/nissibeach.gltf SIZE 256x256 CHANGES
                 ARGS --exposure -1.5)
  gp_window_test(option_env_rotate samples/nissibeach/nissibeach.gltf SIZE 256x256 CHANGES
                 ARGS --env-rotate 90)
  # The worksheet path's rough metals (under auto the rough sample's metals are pbr).
  gp_window_test(option_roughness samples/rough/rough.gltf SIZE 256x256 CHANGES
                 ARGS --shading worksheet --roughness --no-cache)
  # The pbr shading (docs/pbr.md): the window at rest is the headless render, under auto (the
  # pbr sample's spheres), with --shading worksheet instead, and through the P key
  # (auto -> worksheet -> pbr).
  gp_window_test(pbr_parity samples/pbr/pbr_spheres.gltf SIZE 320x320 ALSO_SSAA1)
  gp_window_test(option_shading_worksheet samples/pbr/pbr_spheres.gltf SIZE 256x256 CHANGES
                 ARGS --shading worksheet)
  gp_window_test(keys_shading_pbr samples/rough/rough.gltf SIZE 256x256
                 VIEW_ARGS --keys PP HEADLESS_ARGS --shading pbr)
  gp_window_test(keys_shading_worksheet samples/rough/rough.gltf SIZE 256x256
                 VIEW_ARGS --keys P HEADLESS_ARGS --shading worksheet)
  gp_window_test(option_env_size samples/worksheet/worksheet.gltf SIZE 256x256 CHANGES
                 ARGS --env ${CMAKE_SOURCE_DIR}/samples/hdr/sky.hdr --env-size 8 --part 2)
  gp_window_test(drop_environment_folder samples/worksheet/worksheet.gltf SIZE 320x320
                 VIEW_ARGS --drop ${CMAKE_SOURCE_DIR}/samples/nissibeach
                 HEADLESS_ARGS --env ${CMAKE_SOURCE_DIR}/samples/nissibeach)
endif()
