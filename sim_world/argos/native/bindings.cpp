/*
 * The Python extension: one ARGoS simulator per process (ARGoS's CSimulator is
 * a singleton), loaded once from an experiment file and then reset and stepped
 * from Python. Arrays cross as numpy arrays in ARGoS units; sim_world/argos
 * converts them to the World contract's.
 */
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <argos3/core/simulator/simulator.h>
#include <argos3/core/utility/configuration/argos_exception.h>
#include <argos3/core/utility/logging/argos_log.h>

#include "foraging_loop_functions.h"
#include "physics_reset.h"

namespace py = pybind11;
using namespace argos;

namespace {

swarm::CForagingLoopFunctions* g_pcForaging = nullptr;
std::string g_strLoaded;
swarm::CPhysicsReset g_cPhysicsReset;
std::ostringstream g_cLog;  // ARGoS's [INFO] lines: kept out of the caller's stdout

using FloatArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using ByteArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

swarm::CForagingLoopFunctions& Foraging() {
   if (g_pcForaging == nullptr) throw std::runtime_error("no ARGoS experiment loaded");
   return *g_pcForaging;
}

template <typename F>
auto Guard(F&& f) -> decltype(f()) {
   // ARGoS throws CARGoSException (a std::exception): give Python its whole text.
   try {
      return f();
   } catch (CARGoSException& ex) {
      throw std::runtime_error(std::string("ARGoS: ") + ex.what());
   }
}

void Load(const std::string& str_file) {
   if (g_pcForaging != nullptr) {
      throw std::runtime_error("this process already loaded an ARGoS experiment (" +
                               g_strLoaded + "); ARGoS allows one per process");
   }
   Guard([&] {
      LOG.GetStream().rdbuf(g_cLog.rdbuf());
      CSimulator& cSimulator = CSimulator::GetInstance();
      cSimulator.SetExperimentFileName(str_file);
      cSimulator.LoadExperiment();
      g_pcForaging = &dynamic_cast<swarm::CForagingLoopFunctions&>(
         cSimulator.GetLoopFunctions());
      g_strLoaded = str_file;
      return 0;
   });
}

void Reset(std::uint32_t un_seed, FloatArray c_poses, FloatArray c_pucks) {
   auto& cForaging = Foraging();
   size_t unRobots = cForaging.Robots();
   if (c_poses.ndim() != 2 || c_poses.shape(0) != static_cast<ssize_t>(unRobots) ||
       c_poses.shape(1) != 3) {
      throw std::invalid_argument("poses must have shape (robots, 3)");
   }
   if (c_pucks.ndim() != 2 || c_pucks.shape(1) != 2) {
      throw std::invalid_argument("pucks must have shape (pucks, 2)");
   }
   Guard([&] {
      CSimulator& cSimulator = CSimulator::GetInstance();
      cSimulator.Reset(un_seed);  // the robots go back to their parking spots
      g_cPhysicsReset.Apply(
         dynamic_cast<CDynamics2DEngine&>(cSimulator.GetPhysicsEngine("dyn2d"))
            .GetPhysicsSpace());
      auto tPoses = c_poses.unchecked<2>();
      for (size_t i = 0; i < unRobots; ++i) {
         if (!cForaging.Place(i, tPoses(i, 0), tPoses(i, 1), tPoses(i, 2))) {
            std::ostringstream cMsg;
            cMsg << "robot " << i << " cannot be placed at (" << tPoses(i, 0) << ", "
                 << tPoses(i, 1) << "): ARGoS finds it colliding there";
            throw std::runtime_error(cMsg.str());
         }
      }
      auto tPucks = c_pucks.unchecked<2>();
      std::vector<CVector2> vecPucks;
      for (ssize_t p = 0; p < tPucks.shape(0); ++p) {
         vecPucks.emplace_back(tPucks(p, 0), tPucks(p, 1));
      }
      cForaging.SetPucks(vecPucks);
      for (size_t i = 0; i < unRobots; ++i) cForaging.Command(i, 0.0, 0.0, 0);
      // One still tick with foraging off: the sensors read the start poses.
      cForaging.SetActive(false);
      cSimulator.UpdateSpace();
      cForaging.SetActive(true);
      return 0;
   });
}

void Step(FloatArray c_linear, FloatArray c_angular, ByteArray c_led) {
   auto& cForaging = Foraging();
   auto unRobots = static_cast<ssize_t>(cForaging.Robots());
   if (c_linear.size() != unRobots || c_angular.size() != unRobots ||
       c_led.size() != unRobots) {
      throw std::invalid_argument("commands must have one entry per robot");
   }
   const double* pfLinear = c_linear.data();
   const double* pfAngular = c_angular.data();
   const std::uint8_t* punLED = c_led.data();
   for (ssize_t i = 0; i < unRobots; ++i) {
      cForaging.Command(i, pfLinear[i], pfAngular[i], punLED[i]);
   }
   Guard([&] {
      py::gil_scoped_release cRelease;
      CSimulator::GetInstance().UpdateSpace();
      return 0;
   });
}

py::tuple Observe() {
   auto& cForaging = Foraging();
   auto unRobots = static_cast<ssize_t>(cForaging.Robots());
   FloatArray cProximity({unRobots, ssize_t(swarm::kSectors)});
   py::array_t<std::int8_t> cState({unRobots, ssize_t(swarm::kSectors)});
   FloatArray cHeading({unRobots, ssize_t(swarm::kSectors)});
   FloatArray cPose({unRobots, ssize_t(3)});
   py::array_t<std::uint8_t> cCarrying(unRobots);  // 0/1 (Python makes it bool)
   auto tProximity = cProximity.mutable_unchecked<2>();
   auto tState = cState.mutable_unchecked<2>();
   auto tHeading = cHeading.mutable_unchecked<2>();
   auto tPose = cPose.mutable_unchecked<2>();
   std::uint8_t* punCarrying = cCarrying.mutable_data();
   swarm::SReading psReadings[swarm::kSectors];
   for (ssize_t i = 0; i < unRobots; ++i) {
      cForaging.Sense(i, psReadings);
      for (int k = 0; k < swarm::kSectors; ++k) {
         tProximity(i, k) = psReadings[k].Proximity;
         tState(i, k) = static_cast<std::int8_t>(psReadings[k].State);
         tHeading(i, k) = psReadings[k].Heading;
      }
      cForaging.Pose(i, &tPose(i, 0));
      punCarrying[i] = cForaging.Carrying()[i] ? 1 : 0;
   }
   return py::make_tuple(cProximity, cState, cHeading, cPose, cCarrying);
}

FloatArray Events() {
   // (M, 5): kind (0 delivery, 1 pick-up), robot, x, y, base
   const auto& vecEvents = Foraging().Events();
   FloatArray cOut({static_cast<ssize_t>(vecEvents.size()), ssize_t(5)});
   auto tOut = cOut.mutable_unchecked<2>();
   for (size_t e = 0; e < vecEvents.size(); ++e) {
      const auto& sEvent = vecEvents[e];
      tOut(e, 0) = sEvent.Kind;
      tOut(e, 1) = sEvent.Robot;
      tOut(e, 2) = sEvent.X;
      tOut(e, 3) = sEvent.Y;
      tOut(e, 4) = sEvent.Base;
   }
   return cOut;
}

FloatArray Pucks() {
   const auto& vecPucks = Foraging().Pucks();
   FloatArray cOut({static_cast<ssize_t>(vecPucks.size()), ssize_t(2)});
   auto tOut = cOut.mutable_unchecked<2>();
   for (size_t p = 0; p < vecPucks.size(); ++p) {
      tOut(p, 0) = vecPucks[p].GetX();
      tOut(p, 1) = vecPucks[p].GetY();
   }
   return cOut;
}

py::array_t<std::int64_t> Delivered() {
   const auto& vecDelivered = Foraging().Delivered();
   py::array_t<std::int64_t> cOut(static_cast<ssize_t>(vecDelivered.size()));
   std::int64_t* pnOut = cOut.mutable_data();
   for (size_t b = 0; b < vecDelivered.size(); ++b) pnOut[b] = vecDelivered[b];
   return cOut;
}

}  // namespace

PYBIND11_MODULE(_native, m) {
   m.doc() = "ARGoS3 + Krembot foraging world, stepped from Python (one per process)";
   // No colour codes: at exit ARGoS's logs would write a reset code to their
   // streams (stdout, and LOG's into g_cLog, possibly destroyed by then).
   LOG.DisableColoredOutput();
   LOGERR.DisableColoredOutput();
   m.def("load", &Load, py::arg("experiment_file"), "Load the experiment (once per process).");
   m.def("loaded", [] { return g_strLoaded; }, "The loaded experiment file ('' if none).");
   m.def("reset", &Reset, py::arg("seed"), py::arg("poses"), py::arg("pucks"),
         "Reset ARGoS with `seed`, place the robots (x, y, theta) and the pucks.");
   m.def("step", &Step, py::arg("linear"), py::arg("angular"), py::arg("led"),
         "One tick: linear (m/s) and angular (rad/s) speeds, LED states 0..3.");
   m.def("observe", &Observe,
         "(proximity (N, 8) m, blob state (N, 8) int8 -1: none, blob heading (N, 8) rad, "
         "pose (N, 3), carrying (N,))");
   m.def("events", &Events, "The last tick's events, (M, 5): kind, robot, x, y, base.");
   m.def("pucks", &Pucks, "(P, 2) puck centres, m.");
   m.def("delivered", &Delivered, "(K,) pucks delivered to each base since reset.");
   m.def("clock", [] { return CSimulator::GetInstance().GetSpace().GetSimulationClock(); },
         "ARGoS's tick counter (the settling tick after a reset included).");
   m.def("log", [] { return g_cLog.str(); }, "What ARGoS logged (its [INFO] lines).");
}
