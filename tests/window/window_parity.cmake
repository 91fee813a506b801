# One window parity test (cmake -P): headless render, window screenshot under Xvfb, compare.
# The window's screenshot is its picture at rest, drawn by the headless path's supersampled
# target with the same --ssaa / --msaa defaults: it must be byte-identical to `render`.
# Inputs: CLI, VIEW, XVFB_RUN, SCENE, OUT (path without extension), SIZE, VIEW_SIZE, RESIZE,
# ARGS (extra options for both), VIEW_ARGS (window only), HEADLESS_ARGS (headless only);
# CHANGES (ON/OFF): ARGS must change the headless picture, so that a window ignoring them fails.
# FIRST_CYCLE (a number K, or empty): VIEW_ARGS press keys that change the settings, the first K
# a cycle that the rest repeat; the window's "uploads after" lines must show no geometry or
# cube environment uploaded after the scene's, and nothing at all uploaded after the first
# K keys (what the repeated settings read is uploaded already).
get_filename_component(out_dir ${OUT} DIRECTORY)
file(MAKE_DIRECTORY ${out_dir})
# ARGS and RESIZE arrive as CMake lists; expanded unquoted, each item is one argument.
set(extra ${ARGS})
set(resize ${RESIZE})
set(view_extra ${VIEW_ARGS})
set(headless_extra ${HEADLESS_ARGS})

execute_process(COMMAND ${CLI} render ${SCENE} --size ${SIZE} ${extra} ${headless_extra} -o ${OUT}.headless.png
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "headless render failed (exit ${rc})")
endif()

if(CHANGES)
  execute_process(COMMAND ${CLI} render ${SCENE} --size ${SIZE} ${headless_extra} -o ${OUT}.default.png
                  RESULT_VARIABLE rc)
  execute_process(COMMAND ${CLI} compare ${OUT}.default.png ${OUT}.headless.png --tolerance 0,0
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 4)
    message(FATAL_ERROR "${ARGS} do not change the headless picture (compare exit ${rc}): the test proves nothing")
  endif()
endif()

# xvfb-run -a picks the first free display number; two runs starting at once (another build's
# tests) can pick the same one, and the loser's Xvfb fails to start. That is retried.
foreach(attempt 1 2 3)
  execute_process(COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1080x24"
                          ${VIEW} ${SCENE} --size ${VIEW_SIZE} ${resize} ${extra} ${view_extra}
                          --screenshot ${OUT}.window.png --frames 3
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  string(FIND "${err}" "Xvfb failed to start" xvfb_failed)
  if(xvfb_failed LESS 0)
    break()
  endif()
endforeach()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "window screenshot failed (exit ${rc}): ${err}")
endif()

if(FIRST_CYCLE)
  set(num "([0-9]+)")
  set(line_re "uploads after ([a-z]+) \\([^)]*\\): meshes ${num}, vertex attributes ${num}, textures ${num}, environments ${num}, prefiltered ${num}, brdf tables ${num}")
  string(REGEX MATCHALL "${line_re}" lines "${err}")
  list(LENGTH lines count)
  math(EXPR want "${FIRST_CYCLE} + 2")
  if(count LESS want)
    message(FATAL_ERROR "expected the scene's and at least ${want} - 1 keys' upload lines, got ${count}: ${err}")
  endif()
  set(i 0)
  foreach(line IN LISTS lines)
    string(REGEX MATCH "${line_re}" _ "${line}")
    set(meshes ${CMAKE_MATCH_2})
    set(envs ${CMAKE_MATCH_5})
    set(rest "${CMAKE_MATCH_3} ${CMAKE_MATCH_4} ${CMAKE_MATCH_6} ${CMAKE_MATCH_7}")
    if(i EQUAL 0)
      if(NOT CMAKE_MATCH_1 STREQUAL "scene")
        message(FATAL_ERROR "the first upload line is not the scene's: ${line}")
      endif()
      set(scene_meshes ${meshes})
      set(scene_envs ${envs})
    elseif(NOT CMAKE_MATCH_1 STREQUAL "settings")
      message(FATAL_ERROR "a key's upload line is not a change of settings: ${line}")
    elseif(NOT meshes EQUAL scene_meshes OR NOT envs EQUAL scene_envs)
      message(FATAL_ERROR "key ${i} uploaded geometry or the cube again (scene: meshes ${scene_meshes}, "
                          "environments ${scene_envs}): ${line}")
    endif()
    if(i EQUAL FIRST_CYCLE)
      set(cycle_rest "${rest}")
    elseif(i GREATER FIRST_CYCLE AND NOT rest STREQUAL cycle_rest)
      message(FATAL_ERROR "key ${i} uploaded again what the first ${FIRST_CYCLE} keys uploaded "
                          "(vertex attributes, textures, prefiltered, brdf: ${cycle_rest} -> ${rest}): ${line}")
    endif()
    math(EXPR i "${i} + 1")
  endforeach()
endif()

# --tolerance 0,0: no pixel may differ by more than half a level, i.e. byte-identical.
execute_process(COMMAND ${CLI} compare ${OUT}.window.png ${OUT}.headless.png --tolerance 0,0
                RESULT_VARIABLE rc OUTPUT_VARIABLE metrics)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the window's screenshot ${OUT}.window.png differs from the headless render "
                      "${OUT}.headless.png (compare exit ${rc}): ${metrics}")
endif()
