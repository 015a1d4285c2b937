# nndk-adaptive against dd-adaptive in the closed loop on the dynamic plant, with the
# committed network (no libtorch needed).
advroad_add_test(test_nndk_closed_loop SOURCES test_nndk_closed_loop.cpp LIBS advroad_sim LABELS nndk)
target_compile_definitions(test_nndk_closed_loop PRIVATE ADVROAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
