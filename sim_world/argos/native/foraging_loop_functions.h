/*
 * The foraging task as ARGoS loop functions: walls come from the experiment
 * file; these keep the pucks (flat floor items, not physical bodies), the
 * pucks each robot carries, deliveries to the home bases and pick-ups with
 * uniform respawns, and gather every robot's observation for Python.
 *
 * Every length here is in ARGoS metres (the arena as built, see
 * sim_world/argos/experiment.py); Python converts to the contract's units.
 * Tick order inside CSpace::Update: act (this tick's commands), physics,
 * media, PreStep (deliveries, then pick-ups, in row order), sense + control
 * step (readings of the new poses with this tick's LED colours).
 */
#ifndef SWARM_FORAGING_LOOP_FUNCTIONS_H
#define SWARM_FORAGING_LOOP_FUNCTIONS_H

#include <string>
#include <vector>

#include <argos3/core/simulator/loop_functions.h>
#include <argos3/core/utility/math/rng.h>
#include <argos3/core/utility/math/vector2.h>
#include <argos3/plugins/robots/foot-bot/simulator/footbot_entity.h>

#include "krembot_forager.h"

namespace swarm {

/* One pick-up (kind 1, the puck's centre) or delivery (kind 0, the robot's centre). */
struct SEvent {
   int Kind;
   int Robot;
   argos::Real X, Y;
   int Base;
};

/* What the last tick's sensing gives one robot's sensor, ready for Python. */
struct SReading {
   argos::Real Proximity;  // ARGoS m from the body surface (ray length: nothing)
   int State;              // LED state of the robot seen there, -1: no blob
   argos::Real Heading;    // that robot's heading, rad (NaN: no blob)
};

class CForagingLoopFunctions : public argos::CLoopFunctions {
public:
   void Init(argos::TConfigurationNode& t_tree) override;
   void Reset() override;
   void PreStep() override;

   size_t Robots() const { return m_vecBots.size(); }
   size_t Bases() const { return m_vecBaseCentres.size(); }

   /* Move robot i to (x, y, theta); false if ARGoS finds it colliding there. */
   bool Place(size_t un_robot, argos::Real f_x, argos::Real f_y, argos::Real f_theta);
   void SetPucks(const std::vector<argos::CVector2>& vec_pucks) { m_vecPucks = vec_pucks; }
   /* Foraging off during the settling tick after a reset. */
   void SetActive(bool b_active) { m_bActive = b_active; }
   /* Robot i's next command: linear speed (m/s), turn rate (rad/s), LED state 0..3. */
   void Command(size_t un_robot, argos::Real f_linear, argos::Real f_angular, int n_led);

   void Pose(size_t un_robot, argos::Real* pf_out) const;
   void Sense(size_t un_robot, SReading* ps_out) const;

   const std::vector<argos::CVector2>& Pucks() const { return m_vecPucks; }
   const std::vector<bool>& Carrying() const { return m_vecCarrying; }
   const std::vector<long>& Delivered() const { return m_vecDelivered; }
   const std::vector<SEvent>& Events() const { return m_vecEvents; }

private:
   argos::CVector2 Centre(size_t un_robot) const;
   argos::CVector2 FreeSpot(size_t un_puck) const;
   int Owner(size_t un_observer, const argos::CVector2& c_led) const;
   void Deliver();
   void PickUp();

   std::vector<argos::CFootBotEntity*> m_vecBots;
   std::vector<CKrembotForager*> m_vecControllers;
   std::vector<argos::CVector2> m_vecBaseCentres;
   std::vector<argos::Real> m_vecBaseRadii;
   std::vector<argos::CVector2> m_vecPucks;
   std::vector<bool> m_vecCarrying;
   std::vector<long> m_vecDelivered;
   std::vector<SEvent> m_vecEvents;
   argos::CRandom::CRNG* m_pcRNG = nullptr;
   argos::Real m_fSide = 1.0, m_fPuckRadius = 0.05, m_fPickupRadius = 0.05;
   argos::Real m_fBodyRadius = 0.085, m_fHalfAxle = 0.07, m_fLEDRing = 0.09;
   argos::UInt32 m_unSpawnAttempts = 10000;
   bool m_bActive = false;
};

}  // namespace swarm

#endif
