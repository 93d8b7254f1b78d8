# kairos_loss: which vehicles the sim has lost (liveliness count + silence,
# step timeout). Pure: no middleware, no clock, no I/O.
add_library(kairos_loss STATIC src/loss_detector.cpp)
target_include_directories(kairos_loss PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
kairos_warnings(kairos_loss)
