railvib_add_library(vehicle_track
  SOURCES src/case_blocks.cpp src/contact.cpp src/coupled_system.cpp src/rail_profile.cpp
          src/eigen_vector_ops.cpp src/receptance.cpp src/time_integration.cpp src/track_simulation.cpp
          src/track_structure.cpp src/vehicle.cpp
  PUBLIC_LIBS railvib::common nlohmann_json::nlohmann_json
  PRIVATE_LIBS SUNDIALS::ida_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsolklu_shared
               SUNDIALS::sunmatrixsparse_shared)
