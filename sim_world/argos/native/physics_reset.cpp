#include "physics_reset.h"

#include <stdexcept>

namespace swarm {

namespace {

void CollectShape(cpShape* pt_shape, void* pv_out) {
   static_cast<std::vector<cpShape*>*>(pv_out)->push_back(pt_shape);
}

void CollectConstraint(cpConstraint* pt_constraint, void* pv_out) {
   static_cast<std::vector<cpConstraint*>*>(pv_out)->push_back(pt_constraint);
}

void ZeroImpulse(cpConstraint* pt_constraint) {
   // The foot-bot's model and its drive use only pivot and gear joints.
   if (pt_constraint->klass == cpPivotJointGetClass()) {
      reinterpret_cast<cpPivotJoint*>(pt_constraint)->jAcc = cpvzero;
   } else if (pt_constraint->klass == cpGearJointGetClass()) {
      reinterpret_cast<cpGearJoint*>(pt_constraint)->jAcc = 0.0;
   } else {
      throw std::runtime_error("physics reset: a dynamics2d constraint of an unexpected kind");
   }
}

}  // namespace

void CPhysicsReset::Apply(cpSpace* pt_space) {
   if (m_vecShapes.empty()) {
      cpSpaceEachShape(pt_space, CollectShape, &m_vecShapes);
      cpSpaceEachConstraint(pt_space, CollectConstraint, &m_vecConstraints);
      for (cpShape* ptShape : m_vecShapes) m_vecStatic.push_back(cpBodyIsStatic(ptShape->body));
   }
   for (cpConstraint* ptConstraint : m_vecConstraints) {
      cpSpaceRemoveConstraint(pt_space, ptConstraint);
   }
   // Removing a shape also drops its cached contacts.
   for (size_t i = 0; i < m_vecShapes.size(); ++i) {
      if (m_vecStatic[i]) {
         cpSpaceRemoveStaticShape(pt_space, m_vecShapes[i]);
      } else {
         cpSpaceRemoveShape(pt_space, m_vecShapes[i]);
      }
   }
   for (size_t i = 0; i < m_vecShapes.size(); ++i) {
      if (m_vecStatic[i]) {
         cpSpaceAddStaticShape(pt_space, m_vecShapes[i]);
      } else {
         cpSpaceAddShape(pt_space, m_vecShapes[i]);
      }
   }
   for (cpConstraint* ptConstraint : m_vecConstraints) {
      ZeroImpulse(ptConstraint);
      cpSpaceAddConstraint(pt_space, ptConstraint);
   }
}

}  // namespace swarm
