#include "cli.hpp"

int main(int argc, char** argv) { return usv::sim::usv_sim_main(argc, argv); }
