/*
 * A dynamics2d space brought back to one canonical state at every reset.
 *
 * CSimulator::Reset puts the bodies back and zeroes their speeds, but Chipmunk
 * keeps what a run left behind: the cached contacts and the constraints'
 * accumulated impulses (both warm-start the solver) and the order its
 * spatial index holds the shapes in (the order collisions are solved in).
 * So a second run with the same seed would drift from the first. This
 * removes every shape and constraint and adds them back in the order they
 * had after loading, with the foot-bots' joint impulses zeroed: each reset
 * starts the solver from the same state, as a freshly loaded experiment does.
 */
#ifndef SWARM_PHYSICS_RESET_H
#define SWARM_PHYSICS_RESET_H

#include <vector>

#include <argos3/plugins/simulator/physics_engines/dynamics2d/dynamics2d_engine.h>

namespace swarm {

class CPhysicsReset {
public:
   /* Bring `pt_space` back to the canonical order (recorded on the first call). */
   void Apply(cpSpace* pt_space);

private:
   std::vector<cpShape*> m_vecShapes;
   std::vector<bool> m_vecStatic;
   std::vector<cpConstraint*> m_vecConstraints;
};

}  // namespace swarm

#endif
