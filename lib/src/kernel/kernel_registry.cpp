#include "rockdem/kernel/step_kernel.hpp"

#include <omp.h>

#include <cstdlib>
#include <string>

namespace rockdem {

// The kernels this build compiled (CMake writes the list, widest first).
#define ROCKDEM_KERNEL(symbol) extern const StepKernel symbol;
#include "rockdem_step_kernels.inc"
#undef ROCKDEM_KERNEL

const std::vector<const StepKernel*>& step_kernels() {
  static const std::vector<const StepKernel*> all = {
#define ROCKDEM_KERNEL(symbol) &symbol,
#include "rockdem_step_kernels.inc"
#undef ROCKDEM_KERNEL
  };
  return all;
}

namespace {
// The lists by chunks of `lanes` slots for the kernel about to step: whether each chunk holds
// consecutive pairs p, p + 1, ..., and the room of last_d (its values written by the step).
void lay_out_chunks(PairSchedule& S, int lanes) {
  const std::size_t w = static_cast<std::size_t>(lanes), slots = S.eval_pair.size(), full = slots - slots % w;
  S.eval_consecutive.assign(slots / w, 1);
  for (std::size_t k = 0; k < full; ++k)
    if (S.eval_pair[k] != S.eval_pair[k - k % w] + static_cast<int>(k % w)) S.eval_consecutive[k / w] = 0;
  S.last_d.assign(3 * full, 0.0);
  S.lanes = lanes;
}
}  // namespace

bool prepare_step_scratch(Simulation& s, StepPhases* phases, int lanes) {
  if (phases && phases->thread.size() < static_cast<std::size_t>(omp_get_max_threads()))
    phases->thread.resize(omp_get_max_threads(), {});
  s.breaks.clear();
  s.schedule.dphi.resize(s.el.size());
  if (s.schedule.lanes == lanes) return true;  // laid out for this kernel: last_d is its last step's
  lay_out_chunks(s.schedule, lanes);
  return false;
}
void publish_ready(ReadyTiles& r, long tiles) {
  {
    const std::lock_guard<std::mutex> lock(r.mutex);
    r.tiles.store(tiles);
  }
  r.changed.notify_all();
}
void wait_for_tile(ReadyTiles& r, long tile) {
  std::unique_lock<std::mutex> lock(r.mutex);
  r.changed.wait(lock, [&] { return r.tiles.load() > tile; });
}
void append_break(std::vector<BreakEvent>& to, const BreakEvent& b) { to.push_back(b); }
void append_breaks(std::vector<BreakEvent>& to, const std::vector<BreakEvent>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

namespace {
const StepKernel& choose() {
  std::string built;
  for (const StepKernel* k : step_kernels()) built += (built.empty() ? "" : ", ") + std::string(k->target);
  const char* wanted = std::getenv("ROCKDEM_KERNEL");
  if (!wanted || !*wanted) {
    for (const StepKernel* k : step_kernels())
      if (k->runs_here()) return *k;
    throw KernelError("no step kernel of this build (" + built + ") runs on this CPU");
  }
  for (const StepKernel* k : step_kernels())
    if (wanted == std::string(k->target)) {
      if (!k->runs_here())
        throw KernelError(std::string("ROCKDEM_KERNEL=") + wanted + ": this CPU lacks the instructions of that target");
      return *k;
    }
  throw KernelError(std::string("ROCKDEM_KERNEL=") + wanted + ": not a kernel of this build (" + built + ")");
}
}  // namespace

const StepKernel& step_kernel() {
  static const StepKernel& chosen = choose();
  return chosen;
}

const StepKernel& kernel_of(const Simulation& s) { return s.kernel ? *s.kernel : step_kernel(); }

}  // namespace rockdem
