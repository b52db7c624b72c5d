// next_view BUNDLE X Y YAW: the next best view from a pose, with the runtime alone.
#include <cstdlib>
#include <iostream>

#include "vantage/core/error.h"
#include "vantage/runtime/session.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: next_view BUNDLE X Y YAW\n";
    return 2;
  }
  try {
    const vantage::Bundle b = vantage::Bundle::load(argv[1]);  // validated; arrays mmapped
    vantage::SearchSession session(b);  // nothing explored yet, the bundle's prior
    const vantage::Pose2 robot{std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4])};
    const vantage::Plan p = session.plan(robot);
    std::cout << vantage::dumpJson(vantage::planToJson(p, session)) << "\n";  // = vantage plan
    // The ideal sensor (the view's row of V); on a robot, the cells observe() found in a cloud.
    if (!p.done()) session.taken(p.decision.viewpoint);
    const vantage::SearchState& s = session.search();
    std::cout << "explored " << s.prevAreaM2() << " of " << s.totalAreaM2() << " m²\n";
    return 0;
  } catch (const vantage::Error& e) {
    std::cerr << "next_view: " << e.what() << "\n";
    return 1;
  }
}
