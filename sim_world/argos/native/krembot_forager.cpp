#include "krembot_forager.h"

#include <cmath>

using namespace argos;

namespace swarm {

void CKrembotForager::Init(TConfigurationNode& t_node) {
   // The Krembot base class checks that the experiment gives the Krembot's
   // whole sensor set and sets the plugin's distance ratio.
   KrembotController::Init(t_node);
   m_pcProximity = GetSensor<CCI_FootBotProximitySensor>("footbot_proximity");
   m_pcCamera = GetSensor<CCI_ColoredBlobOmnidirectionalCameraSensor>(
      "colored_blob_omnidirectional_camera");
   m_pcWheels = GetActuator<CCI_DifferentialSteeringActuator>("differential_steering");
   m_pcLEDs = GetActuator<CCI_LEDsActuator>("leds");
   CDegrees cHalfWidth(22.5);
   GetNodeAttributeOrDefault(t_node, "half_width_deg", cHalfWidth, cHalfWidth);
   m_cHalfWidth = ToRadians(cHalfWidth);
   m_pcCamera->Enable();
   Apply();
}

void CKrembotForager::Reset() {
   KrembotController::Reset();
   m_pcCamera->Enable();
   SetCommand(0.0, 0.0, CColor::WHITE);
   m_sSensed = SSensed();
}

void CKrembotForager::SetCommand(Real f_left, Real f_right, const CColor& c_led) {
   m_fLeft = f_left;
   m_fRight = f_right;
   m_cLED = c_led;
   // Set on the actuators now: their values reach the body in the next
   // tick's act phase, which comes before its physics.
   Apply();
}

void CKrembotForager::Apply() {
   m_pcWheels->SetLinearVelocity(m_fLeft, m_fRight);
   m_pcLEDs->SetAllColors(m_cLED);
}

void CKrembotForager::ControlStep() {
   const auto& tRays = m_pcProximity->GetReadings();
   for (int k = 0; k < kSectors; ++k) {
      m_sSensed.Proximity[k] = k < static_cast<int>(tRays.size()) ? tRays[k].Value : 0.0;
      m_sSensed.Blob[k] = false;
   }
   // Each sensor's colour is the nearest blob within its wedge, as the
   // plugin's RGBASensor::readRGBA picks it (sensor k's axis at k * 45 deg).
   for (const auto* pBlob : m_pcCamera->GetReadings().BlobList) {
      for (int k = 0; k < kSectors; ++k) {
         CRadians cOff = pBlob->Angle - CRadians(k * ARGOS_PI / 4.0);
         cOff.SignedNormalize();
         if (Abs(cOff) > m_cHalfWidth) continue;
         if (m_sSensed.Blob[k] && m_sSensed.Distance[k] <= pBlob->Distance) continue;
         m_sSensed.Blob[k] = true;
         m_sSensed.Colour[k] = pBlob->Color;
         m_sSensed.Angle[k] = pBlob->Angle;
         m_sSensed.Distance[k] = pBlob->Distance;
      }
   }
   Apply();  // hold the command until the next one
}

}  // namespace swarm

// The registration macro pastes the class name into a symbol: a bare name.
using swarm::CKrembotForager;
REGISTER_CONTROLLER(CKrembotForager, "swarm_krembot_forager")
