// The production cut: integrator/cut_impl.h with no observer.
#include "integrator/cut_impl.h"

namespace lc {

RGB LightcutEvaluator::evaluate(const ShadingPoint& sp, CutStats* stats) const {
    return runCut(vpls_, forest_, host_, settings_, absoluteFloor_, sp, stats, NoObserver{});
}

}  // namespace lc
