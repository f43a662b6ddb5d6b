// orbiflex-cosim-benchmark RESOURCE_DIRECTORY STOP_TIME STEP TOLERANCE [METHOD]: runs the
// Co-Simulation step driver (cosimulation.hpp) on the component whose resources are there, from 0
// to STOP_TIME s in communication steps of STEP s at relative tolerance TOLERANCE, once per CVODE
// method (or only METHOD: adams, bdf or dq, e.g. for a profile of one), and prints
// internal steps, right-hand sides, Jacobians, wall time and the final pitch, roll and yaw: the data
// behind the choice of method in cosimulation.hpp.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "../component.hpp"
#include "../cosimulation.hpp"

int main(int argc, char** argv) {
  using namespace orbiflex;
  if (argc != 5 && argc != 6) {
    std::cerr << "usage: orbiflex-cosim-benchmark RESOURCE_DIRECTORY STOP_TIME STEP TOLERANCE [adams|bdf|dq]\n";
    return 2;
  }
  try {
    std::string directory = argv[1];
    if (directory.back() != '/') directory += '/';
    const double stopTime = std::stod(argv[2]), step = std::stod(argv[3]), tolerance = std::stod(argv[4]);
    using Method = CoSimulation::Method;
    const std::vector<std::pair<std::string, Method>> methods{
        {"adams", Method::Adams}, {"bdf", Method::Bdf}, {"dq", Method::BdfDifferenceQuotients}};
    const std::string only = argc == 6 ? argv[5] : "";
    if (!only.empty() && only != "adams" && only != "bdf" && only != "dq")
      throw std::invalid_argument("METHOD must be adams, bdf or dq (got " + only + ")");
    for (const auto& [name, method] : methods) {
      if (!only.empty() && name != only) continue;
      const auto component = makeComponent(directory);
      component->setStartTime(0);
      component->exitInitialization();
      CoSimulation cs(*component);
      cs.setMethod(method);
      cs.configure(tolerance, 0);
      const auto begin = std::chrono::steady_clock::now();
      cs.start();
      while (cs.time() < stopTime * (1 - 1e-12)) cs.doStep(std::min(step, stopTime - cs.time()));
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      std::vector<double> x(component->stateCount());
      component->getStates(x.data());
      const CoSimulation::Counters n = cs.counters();
      std::printf("%-70s steps %8ld  rhs %8ld  jacobians %6ld  wall %8.3f s  pitch %.12e roll %.12e yaw %.12e\n",
                  cs.solverName().c_str(), n.steps, n.rhs, n.jacobians, seconds, x[0], x[1], x[2]);
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
