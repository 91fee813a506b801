# One window parity test (cmake -P): headless render, window screenshot under Xvfb, compare.
# The window's screenshot is its picture at rest, drawn by the headless path's supersampled
# target with the same --ssaa / --msaa defaults: it must be byte-identical to `render`.
# Inputs: CLI, VIEW, XVFB_RUN, SCENE, OUT (path without extension), SIZE, VIEW_SIZE, RESIZE,
# ARGS (extra options for both), VIEW_ARGS (window only), HEADLESS_ARGS (headless only);
# CHANGES (ON/OFF): ARGS must change the headless picture, so that a window ignoring them fails.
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

# --tolerance 0,0: no pixel may differ by more than half a level, i.e. byte-identical.
execute_process(COMMAND ${CLI} compare ${OUT}.window.png ${OUT}.headless.png --tolerance 0,0
                RESULT_VARIABLE rc OUTPUT_VARIABLE metrics)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the window's screenshot ${OUT}.window.png differs from the headless render "
                      "${OUT}.headless.png (compare exit ${rc}): ${metrics}")
endif()
