# sphworks::pipeline — sph-run's engine: the four stages of one case and variant in their run
# folder, the manifest, the decision which stage must run again, resuming an interrupted solve.
# It starts the stage executables as processes; it links none of the physics.
add_library(sphworks_pipeline
  src/process.cpp src/hashing.cpp src/manifest.cpp src/stages.cpp src/pipeline.cpp src/sweep.cpp
  src/summary.cpp)
add_library(sphworks::pipeline ALIAS sphworks_pipeline)
target_include_directories(sphworks_pipeline PUBLIC include)
target_link_libraries(sphworks_pipeline
  PUBLIC sphworks::io sphworks::core
  PRIVATE sphworks::options nlohmann_json::nlohmann_json OpenSSL::Crypto)
