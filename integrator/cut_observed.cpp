// The cut that reports every node and culled cluster to a CutObserver (tests/cuts/), compiled apart from the
// production cut (integrator/cut_impl.h says why).
#include "integrator/cut_impl.h"

namespace lc {

RGB LightcutEvaluator::evaluate(const ShadingPoint& sp, CutStats* stats, CutObserver& observer) const {
    return runCut(vpls_, forest_, host_, settings_, absoluteFloor_, sp, stats, ToObserver{&observer});
}

}  // namespace lc
