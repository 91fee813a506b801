# The prefault module (viewer/app/prefault/prefault_audit.c) under LD_AUDIT: a RELRO object
# whose relocation writes one page comes out with all of its 1 MiB copied, and without the
# module with less; and the tool's second start names the module (--timings).
add_library(gp_prefault_relro_object MODULE ${CMAKE_CURRENT_LIST_DIR}/relro_object.c)
set_target_properties(gp_prefault_relro_object PROPERTIES PREFIX "" OUTPUT_NAME relro_object)
add_executable(gp_prefault_probe ${CMAKE_CURRENT_LIST_DIR}/probe.c)
target_link_libraries(gp_prefault_probe PRIVATE ${CMAKE_DL_LIBS})
if(GP_SANITIZE)  # the loader's own code: no sanitizer runtime in the probe or the objects
  foreach(t gp_prefault_relro_object gp_prefault_probe)
    target_compile_options(${t} PRIVATE -fno-sanitize=all)
    target_link_options(${t} PRIVATE -fno-sanitize=all)
  endforeach()
  set(GP_PREFAULT_EXPECTED false)  # a sanitized build does not start itself again
else()
  set(GP_PREFAULT_EXPECTED true)
endif()
add_test(NAME prefault.relro_faulted_in_at_once
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/prefault_test.sh $<TARGET_FILE:gp_prefault_probe>
          $<TARGET_FILE:gp_prefault_relro_object> $<TARGET_FILE:gltf-preview-prefault> $<TARGET_FILE:gltf-preview>
          ${CMAKE_SOURCE_DIR}/samples/worksheet/worksheet.gltf ${CMAKE_BINARY_DIR}/prefault-test ${GP_PREFAULT_EXPECTED})
