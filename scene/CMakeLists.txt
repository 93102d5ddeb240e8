# scene: the table-top analysis as a pipeline of libraries with one-way dependencies:
#   model (scene files, camera, boxes) <- evidence (FCL, rules binding) <- analysis (likelihood,
#   prior, DDMCMC, marginals, scene graph) <- datasets (synth, eval, BOP) and render (graph,
#   overlay, plots, reports); imaging (object database, renderer, pose estimation from images:
#   model <- imaging, with OpenCV's SIFT; only ksmc-scene-imaging links it).
# ksmc::scene is all of them, for the CLI and the tests.
foreach(stage model evidence analysis datasets render imaging)
  add_subdirectory(${stage})
endforeach()

add_library(ksmc_scene INTERFACE)
add_library(ksmc::scene ALIAS ksmc_scene)
target_link_libraries(ksmc_scene INTERFACE ksmc::scene_model ksmc::scene_evidence
                      ksmc::scene_analysis ksmc::scene_datasets ksmc::scene_render)
