# Copies the viewer page (viewer/web) and the parts of three.js it uses (from viewer/node_modules,
# installed by `npm ci` in viewer/) into the folder `armkin serve` serves. Run by the build:
#   cmake -DSRC=<repo>/viewer -DOUT=<build>/viewer -P viewer/copy_assets.cmake
# Only files that changed are copied. Without node_modules the page is copied alone, with a
# warning: `armkin serve` then refuses to start and says how to install three.js.
cmake_minimum_required(VERSION 3.22)
if(NOT SRC OR NOT OUT)
  message(FATAL_ERROR "copy_assets.cmake: pass -DSRC=<viewer folder> -DOUT=<output folder>")
endif()

file(GLOB_RECURSE page_files RELATIVE "${SRC}/web" "${SRC}/web/*")
foreach(relative IN LISTS page_files)
  get_filename_component(dir "${OUT}/${relative}" DIRECTORY)
  file(MAKE_DIRECTORY "${dir}")
  file(COPY_FILE "${SRC}/web/${relative}" "${OUT}/${relative}" ONLY_IF_DIFFERENT)
endforeach()

# three.js: the module build and the addons the page imports (see the import map in index.html):
# controls, labels, and the STL, OBJ and COLLADA loaders for URDF meshes.
set(three "${SRC}/node_modules/three")
set(vendor
  "build/three.module.js=three.module.js"
  "build/three.core.js=three.core.js"
  "examples/jsm/controls/OrbitControls.js=addons/controls/OrbitControls.js"
  "examples/jsm/controls/TransformControls.js=addons/controls/TransformControls.js"
  "examples/jsm/renderers/CSS2DRenderer.js=addons/renderers/CSS2DRenderer.js"
  "examples/jsm/loaders/STLLoader.js=addons/loaders/STLLoader.js"
  "examples/jsm/loaders/OBJLoader.js=addons/loaders/OBJLoader.js"
  "examples/jsm/loaders/ColladaLoader.js=addons/loaders/ColladaLoader.js"
  "examples/jsm/loaders/collada/ColladaParser.js=addons/loaders/collada/ColladaParser.js"
  "examples/jsm/loaders/collada/ColladaComposer.js=addons/loaders/collada/ColladaComposer.js"
  "examples/jsm/loaders/TGALoader.js=addons/loaders/TGALoader.js"
  "LICENSE=LICENSE")
if(NOT EXISTS "${three}/package.json")
  message(WARNING "viewer: three.js is not installed (no ${three}); run viewer/setup.sh "
                  "(npm ci in viewer/), then build again. `armkin serve` needs it.")
  return()
endif()
foreach(pair IN LISTS vendor)
  string(REPLACE "=" ";" pair "${pair}")
  list(GET pair 0 from)
  list(GET pair 1 to)
  get_filename_component(dir "${OUT}/vendor/three/${to}" DIRECTORY)
  file(MAKE_DIRECTORY "${dir}")
  file(COPY_FILE "${three}/${from}" "${OUT}/vendor/three/${to}" ONLY_IF_DIFFERENT)
endforeach()
