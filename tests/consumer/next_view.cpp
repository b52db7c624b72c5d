// next_view BUNDLE X Y YAW: the next best view from a pose, with the runtime alone.
#include <cstdlib>
#include <iostream>

#include "vantage/core/error.h"
#include "vantage/runtime/plan.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: next_view BUNDLE X Y YAW\n";
    return 2;
  }
  try {
    const vantage::Bundle b = vantage::Bundle::load(argv[1]);  // validated; arrays mmapped
    vantage::SearchState s(b);                                 // nothing explored yet
    const vantage::Pose2 robot{std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4])};
    const vantage::Plan p = vantage::planNextView(b, s, robot, vantage::Policy::kViewpointTime);
    std::cout << vantage::planJson(p) << "\n";  // what `vantage plan` prints
    // The ideal sensor (the view's row of V); on a robot, applyObservation() of a real cloud.
    if (!p.done()) s.observe(p.decision.viewpoint);
    std::cout << "explored " << s.prevAreaM2() << " of " << s.totalAreaM2() << " m²\n";
    return 0;
  } catch (const vantage::Error& e) {
    std::cerr << "next_view: " << e.what() << "\n";
    return 1;
  }
}
