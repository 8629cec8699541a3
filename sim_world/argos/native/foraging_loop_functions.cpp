#include "foraging_loop_functions.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <argos3/core/utility/configuration/argos_exception.h>
#include <argos3/core/utility/string_utilities.h>

using namespace argos;

namespace swarm {

namespace {

// LED state -> colour. "Off" is shown white: every robot keeps lit LEDs so the
// camera tells it from a wall whatever it shows (as sim_world/argos_sensing.py
// models the plugin); the other three are the colours the Krembot's
// RGBASensor::readColor distinguishes.
const CColor kPalette[4] = {CColor::WHITE, CColor::GREEN, CColor::RED, CColor::BLUE};

int StateOf(const CColor& c_colour) {
   for (int i = 0; i < 4; ++i) {
      if (kPalette[i] == c_colour) return i;
   }
   return 0;  // a lit LED of another colour is still a robot
}

}  // namespace

void CForagingLoopFunctions::Init(TConfigurationNode& t_tree) {
   TConfigurationNode& tForaging = GetNode(t_tree, "foraging");
   GetNodeAttribute(tForaging, "side", m_fSide);
   GetNodeAttribute(tForaging, "puck_radius", m_fPuckRadius);
   GetNodeAttribute(tForaging, "pickup_radius", m_fPickupRadius);
   GetNodeAttribute(tForaging, "body_radius", m_fBodyRadius);
   GetNodeAttribute(tForaging, "led_ring", m_fLEDRing);
   GetNodeAttribute(tForaging, "spawn_attempts", m_unSpawnAttempts);
   std::string strBases;
   GetNodeAttribute(tForaging, "bases", strBases);  // "x,y,r;x,y,r;..."
   std::vector<std::string> vecBases;
   Tokenize(strBases, vecBases, ";");
   for (const std::string& strBase : vecBases) {
      Real pfValues[3];
      ParseValues<Real>(strBase, 3, pfValues, ',');  // throws on a malformed base
      m_vecBaseCentres.emplace_back(pfValues[0], pfValues[1]);
      m_vecBaseRadii.push_back(pfValues[2]);
   }
   // Robot i is the foot-bot "kb<i>"; the space's map is ordered by id, not row.
   CSpace::TMapPerType& tBots = GetSpace().GetEntitiesByType("foot-bot");
   m_vecBots.assign(tBots.size(), nullptr);
   for (auto& tEntry : tBots) {
      auto* pcBot = any_cast<CFootBotEntity*>(tEntry.second);
      size_t unRow = FromString<size_t>(pcBot->GetId().substr(2));
      if (unRow >= m_vecBots.size() || m_vecBots[unRow] != nullptr) {
         THROW_ARGOSEXCEPTION("foot-bot ids must be kb0..kb" << tBots.size() - 1);
      }
      m_vecBots[unRow] = pcBot;
   }
   for (CFootBotEntity* pcBot : m_vecBots) {
      auto* pcController =
         dynamic_cast<CKrembotForager*>(&pcBot->GetControllableEntity().GetController());
      if (pcController == nullptr) {
         THROW_ARGOSEXCEPTION(pcBot->GetId() << " does not run swarm_krembot_forager");
      }
      m_vecControllers.push_back(pcController);
   }
   if (!m_vecBots.empty()) {
      m_fHalfAxle = std::abs(m_vecBots[0]->GetWheeledEntity().GetWheelPosition(0).GetY());
   }
   m_pcRNG = CRandom::CreateRNG("argos");
   Reset();
}

void CForagingLoopFunctions::Reset() {
   m_vecCarrying.assign(m_vecBots.size(), false);
   m_vecDelivered.assign(m_vecBaseCentres.size(), 0);
   m_vecEvents.clear();
   m_bActive = false;
}

bool CForagingLoopFunctions::Place(size_t un_robot, Real f_x, Real f_y, Real f_theta) {
   CQuaternion cOrientation;
   cOrientation.FromAngleAxis(CRadians(f_theta), CVector3::Z);
   return m_vecBots.at(un_robot)->GetEmbodiedEntity().MoveTo(CVector3(f_x, f_y, 0.0),
                                                             cOrientation);
}

void CForagingLoopFunctions::Command(size_t un_robot, Real f_linear, Real f_angular,
                                     int n_led) {
   // Differential drive: the wheels at +-half axle; the actuator takes cm/s.
   Real fLeft = (f_linear - f_angular * m_fHalfAxle) * 100.0;
   Real fRight = (f_linear + f_angular * m_fHalfAxle) * 100.0;
   m_vecControllers.at(un_robot)->SetCommand(fLeft, fRight, kPalette[n_led & 3]);
}

CVector2 CForagingLoopFunctions::Centre(size_t un_robot) const {
   const CVector3& cPos = m_vecBots[un_robot]->GetEmbodiedEntity().GetOriginAnchor().Position;
   return CVector2(cPos.GetX(), cPos.GetY());
}

void CForagingLoopFunctions::Pose(size_t un_robot, Real* pf_out) const {
   const SAnchor& sOrigin = m_vecBots.at(un_robot)->GetEmbodiedEntity().GetOriginAnchor();
   CRadians cZ, cY, cX;
   sOrigin.Orientation.ToEulerAngles(cZ, cY, cX);
   pf_out[0] = sOrigin.Position.GetX();
   pf_out[1] = sOrigin.Position.GetY();
   pf_out[2] = cZ.SignedNormalize().GetValue();
}

int CForagingLoopFunctions::Owner(size_t un_observer, const CVector2& c_led) const {
   // The robot an LED belongs to: the one whose LED ring passes nearest it.
   int nBest = -1;
   Real fBest = std::numeric_limits<Real>::infinity();
   for (size_t j = 0; j < m_vecBots.size(); ++j) {
      if (j == un_observer) continue;
      Real fOff = std::abs((Centre(j) - c_led).Length() - m_fLEDRing);
      if (fOff < fBest) {
         fBest = fOff;
         nBest = static_cast<int>(j);
      }
   }
   return nBest;
}

void CForagingLoopFunctions::Sense(size_t un_robot, SReading* ps_out) const {
   const SSensed& sSensed = m_vecControllers.at(un_robot)->Sensed();
   Real pfPose[3];
   Pose(un_robot, pfPose);
   for (int k = 0; k < kSectors; ++k) {
      SReading& sOut = ps_out[k];
      sOut.Proximity = sSensed.Proximity[k];
      sOut.State = -1;
      sOut.Heading = std::numeric_limits<Real>::quiet_NaN();
      if (!sSensed.Blob[k]) continue;
      sOut.State = StateOf(sSensed.Colour[k]);
      // The camera gives a blob's colour, bearing and distance, not whose LED
      // it is: the sensed robot's heading comes from its entity (docs/model.md).
      Real fBearing = pfPose[2] + sSensed.Angle[k].GetValue();
      Real fRange = sSensed.Distance[k] * 0.01;  // cm -> m
      CVector2 cLED(pfPose[0] + fRange * std::cos(fBearing),
                    pfPose[1] + fRange * std::sin(fBearing));
      int nOwner = Owner(un_robot, cLED);
      if (nOwner >= 0) {
         Real pfOther[3];
         Pose(nOwner, pfOther);
         sOut.Heading = pfOther[2];
      }
   }
}

CVector2 CForagingLoopFunctions::FreeSpot(size_t un_puck) const {
   // Uniform over the floor a puck fits on; free of bases, other pucks and robot
   // bodies (the same bounds as sim_world.placement.free_spot_among).
   CRange<Real> cRange(m_fPuckRadius, m_fSide - m_fPuckRadius);
   Real fPucks2 = 4.0 * m_fPuckRadius * m_fPuckRadius;
   Real fBodies2 = (m_fPuckRadius + m_fBodyRadius) * (m_fPuckRadius + m_fBodyRadius);
   for (UInt32 unTry = 0; unTry < m_unSpawnAttempts; ++unTry) {
      Real fX = m_pcRNG->Uniform(cRange);
      CVector2 cSpot(fX, m_pcRNG->Uniform(cRange));
      bool bFree = true;
      for (size_t b = 0; bFree && b < m_vecBaseCentres.size(); ++b) {
         Real fR = m_vecBaseRadii[b] + m_fPuckRadius;
         bFree = (cSpot - m_vecBaseCentres[b]).SquareLength() >= fR * fR;
      }
      for (size_t p = 0; bFree && p < m_vecPucks.size(); ++p) {
         bFree = p == un_puck || (cSpot - m_vecPucks[p]).SquareLength() >= fPucks2;
      }
      for (size_t r = 0; bFree && r < m_vecBots.size(); ++r) {
         bFree = (cSpot - Centre(r)).SquareLength() >= fBodies2;
      }
      if (bFree) return cSpot;
   }
   THROW_ARGOSEXCEPTION("no free spot for a puck after " << m_unSpawnAttempts
                        << " random draws; use fewer pucks or robots");
}

void CForagingLoopFunctions::Deliver() {
   for (size_t i = 0; i < m_vecBots.size(); ++i) {
      if (!m_vecCarrying[i]) continue;
      CVector2 cCentre = Centre(i);
      for (size_t b = 0; b < m_vecBaseCentres.size(); ++b) {
         if ((cCentre - m_vecBaseCentres[b]).SquareLength() <
             m_vecBaseRadii[b] * m_vecBaseRadii[b]) {
            m_vecCarrying[i] = false;
            ++m_vecDelivered[b];
            m_vecEvents.push_back({0, static_cast<int>(i), cCentre.GetX(), cCentre.GetY(),
                                   static_cast<int>(b)});
            break;  // the first base in the configuration's order
         }
      }
   }
}

void CForagingLoopFunctions::PickUp() {
   // A puck respawned this tick is not taken again in it (its old spot counts).
   std::vector<CVector2> vecBefore = m_vecPucks;
   std::vector<bool> vecTaken(m_vecPucks.size(), false);
   Real fReach2 = m_fPickupRadius * m_fPickupRadius;
   for (size_t i = 0; i < m_vecBots.size(); ++i) {
      if (m_vecCarrying[i]) continue;
      CVector2 cCentre = Centre(i);
      int nBest = -1;
      Real fBest = std::numeric_limits<Real>::infinity();
      for (size_t p = 0; p < vecBefore.size(); ++p) {
         Real fD2 = (cCentre - vecBefore[p]).SquareLength();
         if (fD2 <= fReach2 && !vecTaken[p] && fD2 < fBest) {
            fBest = fD2;
            nBest = static_cast<int>(p);
         }
      }
      if (nBest < 0) continue;
      vecTaken[nBest] = true;
      m_vecCarrying[i] = true;
      const CVector2& cPuck = vecBefore[nBest];
      m_vecEvents.push_back({1, static_cast<int>(i), cPuck.GetX(), cPuck.GetY(), -1});
      m_vecPucks[nBest] = FreeSpot(nBest);
   }
}

void CForagingLoopFunctions::PreStep() {
   m_vecEvents.clear();
   if (!m_bActive) return;
   Deliver();
   PickUp();
}

}  // namespace swarm

using swarm::CForagingLoopFunctions;
REGISTER_LOOP_FUNCTIONS(CForagingLoopFunctions, "swarm_foraging")
