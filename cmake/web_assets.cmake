# The browser viewer's files (web/viewer/) compiled into the library: a
# source generated at build time holds their bytes (cmake/embed_files.cmake),
# so `motionsim view` writes self-contained pages without npm or any file
# beside the binary.
set(MOTIONSIM_WEB_ASSETS
  web/viewer/viewer.html
  web/viewer/viewer.css
  web/viewer/decode.js
  web/viewer/pose.js
  web/viewer/camera.js
  web/viewer/scene.js
  web/viewer/plots.js
  web/viewer/controls.js
  web/viewer/main.js)
set(web_asset_paths)
foreach(asset ${MOTIONSIM_WEB_ASSETS})
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${asset})
    message(FATAL_ERROR "listed web asset ${asset} does not exist")
  endif()
  list(APPEND web_asset_paths ${PROJECT_SOURCE_DIR}/${asset})
endforeach()
set(web_assets_source ${PROJECT_BINARY_DIR}/generated/web_assets.cpp)
string(REPLACE ";" "|" web_asset_arg "${web_asset_paths}")
add_custom_command(
  OUTPUT ${web_assets_source}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${web_assets_source} "-DINPUTS=${web_asset_arg}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${web_asset_paths} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the viewer's web files"
  VERBATIM)
target_sources(motionsim PRIVATE ${web_assets_source})
