add_library(ksmc_infer INTERFACE)
target_link_libraries(ksmc_infer INTERFACE ksmc_ground Threads::Threads)
