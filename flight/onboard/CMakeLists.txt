# flight/onboard: the onboard software as one object without middleware or
# clock (estimate source, flight stack, exploration job, flight recorder).
# flight/app puts it on DDS and gives it a thread for the exploration job.
mcq_library(mcq_onboard
  SOURCES onboard.cpp estimate_source.cpp exploration_stage.cpp flight_recorder.cpp downlink_store.cpp checkpoint.cpp
  PUBLIC_LIBS mcq_autonomy)
