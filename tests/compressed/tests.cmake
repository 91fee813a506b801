# Compressed glTF (EXT_meshopt_compression, KHR_draco_mesh_compression, EXT_texture_webp):
# assets made at test time by gltfpack, draco_transcoder and cwebp, rendered against their
# sources within stated tolerances (docs/limits.md).
add_test(NAME compressed.renders
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/compressed_renders.sh $<TARGET_FILE:gltf-preview>
          ${CMAKE_BINARY_DIR}/compressed-out)
