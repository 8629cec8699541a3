/*
 * The Krembot controller of the argos backend: a thin adapter, no behaviour.
 *
 * Each tick it keeps what the Krembot's own sensors read (the 8 proximity
 * rays and, per sensor, the nearest coloured blob the omnidirectional camera
 * sees within the sensor's wedge) and applies the wheel speeds and LED colour
 * it was last given. The robot's decisions are made in Python (swarm_rl);
 * this class only carries them to the simulated body.
 */
#ifndef SWARM_KREMBOT_FORAGER_H
#define SWARM_KREMBOT_FORAGER_H

#include <array>

#include <argos3/core/utility/datatypes/color.h>
#include <argos3/core/utility/math/angles.h>
#include <argos3/plugins/robots/foot-bot/control_interface/ci_footbot_proximity_sensor.h>
#include <argos3/plugins/robots/generic/control_interface/ci_colored_blob_omnidirectional_camera_sensor.h>
#include <argos3/plugins/robots/generic/control_interface/ci_differential_steering_actuator.h>
#include <argos3/plugins/robots/generic/control_interface/ci_leds_actuator.h>
#include <controller/krembot_controller.h>

namespace swarm {

constexpr int kSectors = 8;

/* What one Krembot sensed in the last tick, in ARGoS units. */
struct SSensed {
   /* Proximity ray readings: m from the body surface (the ray's length: nothing hit). */
   std::array<argos::Real, kSectors> Proximity{};
   /* Nearest blob per sensor wedge: found, its colour, bearing (robot frame) and distance (cm). */
   std::array<bool, kSectors> Blob{};
   std::array<argos::CColor, kSectors> Colour{};
   std::array<argos::CRadians, kSectors> Angle{};
   std::array<argos::Real, kSectors> Distance{};
};

class CKrembotForager : public KrembotController {
public:
   void Init(argos::TConfigurationNode& t_node) override;
   void ControlStep() override;
   void Reset() override;

   /* The next tick's wheel speeds (cm/s, as the actuator takes them) and LED colour. */
   void SetCommand(argos::Real f_left, argos::Real f_right, const argos::CColor& c_led);

   const SSensed& Sensed() const { return m_sSensed; }

private:
   void Apply();

   argos::CCI_FootBotProximitySensor* m_pcProximity = nullptr;
   argos::CCI_ColoredBlobOmnidirectionalCameraSensor* m_pcCamera = nullptr;
   argos::CCI_DifferentialSteeringActuator* m_pcWheels = nullptr;
   argos::CCI_LEDsActuator* m_pcLEDs = nullptr;
   /* Half the angular width of a sensor's wedge for blobs (the plugin: 22.5 deg). */
   argos::CRadians m_cHalfWidth = argos::CRadians::PI / 8.0;
   argos::Real m_fLeft = 0.0, m_fRight = 0.0;
   argos::CColor m_cLED = argos::CColor::WHITE;
   SSensed m_sSensed;
};

}  // namespace swarm

#endif
