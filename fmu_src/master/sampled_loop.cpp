// A sampled FMI 2.0 Co-Simulation loop run in C: a plant FMU and controller FMUs exchanging values
// at given communication points, what orbiflex.control.closed_loop.simulate_cosimulation_loop does
// there (python_harness/orbiflex/fmu/master.py binds it with ctypes), without a round trip from
// Python per FMI call (about 1.2 us each through ctypes, six per point: a sixth of the loop's time).
// It imports the FMUs as any master does, through their fmi2GetReal, fmi2SetReal and fmi2DoStep;
// it knows nothing of what they compute.
//
// At communication point k (time t_k = points[k]):
//   1. rows[k] = the plant's `recorded` values (its states, then the recorded outputs);
//   2. each controller due at k (due[k][j]): its inputs = the plant's values `plantReads`, then
//      its outputs (which must be finite) held as the plant inputs `slots`, then it steps from its
//      time to t_k + sampleTime;
//   3. inputRows[k] = the plant's held inputs u; unless k is the last point, the plant gets u and
//      steps to t_{k+1}.
// A step of size end - time from `time`, `time` then set to end: as orbiflex.fmu.slave.Slave.step_to.
#include <cmath>
#include <cstddef>
#include <cstdint>

extern "C" {

typedef int (*OrbiflexGetReal)(void*, const unsigned*, std::size_t, double*);
typedef int (*OrbiflexSetReal)(void*, const unsigned*, std::size_t, const double*);
typedef int (*OrbiflexDoStep)(void*, double, double, int);

// One FMU instance.
struct OrbiflexSlave {
  void* component;
  OrbiflexGetReal getReal;
  OrbiflexSetReal setReal;
  OrbiflexDoStep doStep;
  double time;  // its communication point, s (advanced by the loop)
};

// A controller FMU, sampled every sampleTime seconds.
struct OrbiflexBlock {
  OrbiflexSlave slave;
  double sampleTime;
  std::size_t nInputs;
  const unsigned* plantReads;  // the plant value references it reads, one per input
  const unsigned* inputs;      // its input value references
  double* inputValues;
  std::size_t nOutputs;
  const unsigned* outputs;     // its output value references
  double* outputValues;        // after a failure at its outputs, what they were
  const std::int64_t* slots;   // the plant input each output drives (index into u)
};

struct OrbiflexLoop {
  OrbiflexSlave plant;
  std::size_t nRecorded;
  const unsigned* recorded;
  std::size_t nInputs;
  const unsigned* inputs;  // the plant's inputs
  double* u;               // their held values
  std::size_t nBlocks;
  OrbiflexBlock* blocks;
  std::size_t nPoints;
  const double* points;
  const unsigned char* due;  // nPoints x nBlocks
  double* rows;              // nPoints x nRecorded
  double* inputRows;         // nPoints x nInputs
};

// Where the loop stopped: the point, the block (-1: the plant), the call (OrbiflexCall) and the
// status it returned.
enum OrbiflexCall {
  kReadRecorded, kReadForBlock, kSetBlockInputs, kGetBlockOutputs, kNonFiniteOutputs, kStepBlock,
  kSetPlantInputs, kStepPlant
};
struct OrbiflexFailure {
  long point, block;
  int call, status;
};

// Communication points first to last - 1; 0, or 1 with `failure` set at a status above fmi2Warning
// or a non-finite controller output (the loop stops there).
int orbiflex_run_loop(OrbiflexLoop* loop, std::size_t first, std::size_t last, OrbiflexFailure* failure) {
  constexpr int kWarning = 1;  // fmi2Warning: the call did its work
  OrbiflexSlave& plant = loop->plant;
  for (std::size_t k = first; k < last; ++k) {
    auto failed = [&](long block, int call, int status) {
      *failure = OrbiflexFailure{static_cast<long>(k), block, call, status};
      return 1;
    };
    const double t = loop->points[k];
    int s = 0;
    double* row = loop->rows + k * loop->nRecorded;
    if (loop->nRecorded > 0 && (s = plant.getReal(plant.component, loop->recorded, loop->nRecorded, row)) > kWarning)
      return failed(-1, kReadRecorded, s);
    for (std::size_t j = 0; j < loop->nBlocks; ++j) {
      if (!loop->due[k * loop->nBlocks + j]) continue;
      OrbiflexBlock& b = loop->blocks[j];
      const long self = static_cast<long>(j);
      if (b.nInputs > 0) {
        if ((s = plant.getReal(plant.component, b.plantReads, b.nInputs, b.inputValues)) > kWarning)
          return failed(self, kReadForBlock, s);
        if ((s = b.slave.setReal(b.slave.component, b.inputs, b.nInputs, b.inputValues)) > kWarning)
          return failed(self, kSetBlockInputs, s);
      }
      if (b.nOutputs > 0 && (s = b.slave.getReal(b.slave.component, b.outputs, b.nOutputs, b.outputValues)) > kWarning)
        return failed(self, kGetBlockOutputs, s);
      for (std::size_t i = 0; i < b.nOutputs; ++i)
        if (!std::isfinite(b.outputValues[i])) return failed(self, kNonFiniteOutputs, 0);
      for (std::size_t i = 0; i < b.nOutputs; ++i) loop->u[b.slots[i]] = b.outputValues[i];
      const double end = t + b.sampleTime;
      if ((s = b.slave.doStep(b.slave.component, b.slave.time, end - b.slave.time, 1)) > kWarning)
        return failed(self, kStepBlock, s);
      b.slave.time = end;
    }
    for (std::size_t i = 0; i < loop->nInputs; ++i) loop->inputRows[k * loop->nInputs + i] = loop->u[i];
    if (k + 1 < loop->nPoints) {
      if (loop->nInputs > 0 && (s = plant.setReal(plant.component, loop->inputs, loop->nInputs, loop->u)) > kWarning)
        return failed(-1, kSetPlantInputs, s);
      const double next = loop->points[k + 1];
      if ((s = plant.doStep(plant.component, plant.time, next - plant.time, 1)) > kWarning)
        return failed(-1, kStepPlant, s);
      plant.time = next;
    }
  }
  return 0;
}

}  // extern "C"
