# Small programs a game or tool programmer copies from; each is built and run by CTest.
labanseg_layer(samples USES plugin DIRS samples)
add_subdirectory(state_machine_player)
add_subdirectory(live_input)
add_subdirectory(engine_host)
