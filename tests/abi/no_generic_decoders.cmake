# Only the formats the API names are decoded (PNG and JPEG by signature, EXR by magic): no source of
# the product calls OpenCV's decoders of arbitrary bytes (cv::imdecode, cv::imread), which accept
# WebP, BMP, TIFF, JPEG 2000 and others whatever the file is named.
# Run: cmake -DROOT=<source dir> -P this.
set(found)
foreach(dir core capi samples bindings)
  file(GLOB_RECURSE sources ${ROOT}/${dir}/*.c ${ROOT}/${dir}/*.h ${ROOT}/${dir}/*.cpp
       ${ROOT}/${dir}/*.hpp ${ROOT}/${dir}/*.py ${ROOT}/${dir}/*.cs)
  foreach(src ${sources})
    file(STRINGS ${src} hits REGEX "imdecode|imread[^a-z_]|IMREAD_")
    foreach(hit ${hits})
      file(RELATIVE_PATH rel ${ROOT} ${src})
      list(APPEND found "${rel}: ${hit}")
    endforeach()
  endforeach()
endforeach()
if(found)
  string(REPLACE ";" "\n  " shown "${found}")
  message(FATAL_ERROR "generic image decoders called:\n  ${shown}")
endif()
message("no cv::imdecode / cv::imread in core, capi, samples or bindings")
