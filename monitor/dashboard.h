// The operator dashboard: one drawing code path, used by the GLFW window and the off-screen
// snapshot alike. Panels (monitor/*_panel.h, top_down.h) are free functions over the snapshot;
// the dashboard lays them out on the display, keeps the camera images on the GPU and returns
// what the operator asked for, which the caller carries out (the drawing does no I/O and
// touches no engine). Call between ImGui::NewFrame() and ImGui::Render(), with the GL context
// of the GuiContext current.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/stats.h"
#include "engine/config.h"
#include "hw/replay_sensors.h"
#include "monitor/colormap.h"
#include "monitor/gl_util.h"
#include "monitor/history.h"
#include "monitor/image_orientation.h"
#include "monitor/monitor_options.h"
#include "monitor/robot_view.h"
#include "robot/drive_session.h"
#include "robot/floor_calibration_wizard.h"
#include "robot/latest_snapshot_sink.h"

namespace tofguard::monitor {

// The course of a drive seen from above (robot::DrawCourse), made once for the drive panel.
struct CourseMap {
  robot::CourseArea area;
  cv::Mat image;  // BGR
  std::vector<hw::Pose2> waypoints;
  Footprint footprint;
  double time_limit_s = 0.0;
};

// Everything one frame reads; the dashboard modifies none of it.
struct DashboardInput {
  const robot::CycleSnapshot* snapshot = nullptr;  // required; may be !valid (nothing yet)
  const engine::RobotConfig* config = nullptr;     // required
  const RobotView* robot = nullptr;                // required, made from *config
  TimingSummary latency;                           // end-to-end, over the run
  uint64_t engine_dropped = 0;                     // cycles dropped before the graph
  int64_t now_wall_ns = 0;                         // steady clock, for ages
  bool interactive = false;                        // run controls enabled
  bool paused = false;
  bool finished = false;                     // the engine ran all its cycles
  engine::ProcessingOptions engine_options;  // in force in the engine now
  std::vector<std::string> step_names;       // of CycleSnapshot::step_ns (Engine::StepNames())
  std::vector<std::string> scenes;  // scene files to choose from ("" = the embedded default)
  std::string scene;                // the one running
  // A replay's recording (null for a scene): the seek control's range and the cycles' seqs.
  const hw::RecordingIndex* replay = nullptr;
  // A closed-loop drive (robot/drive_session.h): the run so far and its course; null otherwise.
  std::shared_ptr<const robot::DriveResult> drive;
  std::shared_ptr<const CourseMap> course_map;
  // A robot over DDS (monitor --connect): where its data comes from; "" = this process's engine.
  std::string remote;
};

enum class CameraImage { kDepth = 0, kUncertainty = 1, kClasses = 2 };
inline constexpr int kCameraImageCount = 3;

// Where a camera image was drawn in the last frame: for hover read-outs and for tests.
struct ImagePlacement {
  int camera = 0;
  CameraImage kind = CameraImage::kDepth;
  cv::Rect2f screen;  // display pixels, top-left origin
  cv::Size sensor;    // the sensor image's size
  ImageOrientation orientation;
};

// The sensor pixel under a screen point, if the point is on the image.
std::optional<cv::Point> ScreenToSensor(const ImagePlacement& placement, cv::Point2f screen);
// The screen point at the centre of a sensor pixel.
cv::Point2f SensorToScreen(const ImagePlacement& placement, cv::Point uv);

struct PixelRef {
  int camera = 0;
  cv::Point uv;
  friend bool operator==(const PixelRef&, const PixelRef&) = default;
};

// The 3D view's orbit camera: looking at a point `target_x_m` ahead of the base origin on the
// floor from `distance_m` away, `yaw_deg` around the vertical from behind-left, `pitch_deg`
// above the floor.
struct View3dState {
  double yaw_deg = 200.0;
  double pitch_deg = 35.0;
  double distance_m = 2.2;
  double target_x_m = 0.6;
};

enum class RobotPanelTab { kTopDown, k3d };

// State of the panels that show things.
struct ViewState {
  MonitorOptions display;
  std::vector<ImagePlacement> placements;  // this frame's
  std::optional<PixelRef> hovered;         // this frame's
  std::optional<PixelRef> pinned;          // clicked; click again to release
  // The top-down view's zoom (mouse wheel) and pan (drag, base-frame metres); a double-click
  // resets both.
  float top_down_zoom = 1.0f;
  cv::Point2d top_down_pan_m;
  View3dState view3d;
  std::optional<RobotPanelTab> select_robot_tab;  // shown from the next frame on
};

enum class ControlsTab { kRun, kProcessing, kFloorCalibration };

// The run controls' edits, kept until applied.
struct ControlsState {
  std::optional<ControlsTab> select_tab;  // shown from the next frame on
  engine::ProcessingOptions edit;
  bool edit_loaded = false;  // edit holds the engine's options (loaded on first draw)
  std::string options_path = "processing_options.yaml";
  // The preset the edit is compared with ("" = none; first the robot's own preset) and its
  // processing options (monitor/preset_options.h), loaded when the selection changes.
  std::string preset;
  bool preset_chosen = false;
  std::string preset_loaded;
  std::optional<engine::ProcessingOptions> preset_options;
  // The floor-calibration wizard (made on first draw, for the input's robot), fed every new
  // snapshot; its commit is an action.
  std::optional<robot::FloorCalibrationWizard> wizard;
  int wizard_frames = 15;
  std::string floor_model_path = "floor_model.yaml";
  int seek_cycle = 0;          // the replay's seek slider
  bool seek_dragging = false;  // the slider is held: it shows its own value, not the cycle's
  std::string message;         // the outcome of the last action
  bool message_is_error = false;
};

// The camera images as shown (upright, RGBA), made on the CPU from a snapshot.
struct CameraImages {
  std::array<std::array<cv::Mat, kCameraImageCount>, kMaxCameras> shown;  // the first N used
  RgbaImage sensor;  // scratch, in the sensor's orientation
};
// Colours and turns upright every camera's depth, dL and classification images of `snapshot`:
// the CPU work of a new snapshot in the GUI, buffers reused.
void MakeCameraImages(const robot::CycleSnapshot& snapshot, const RobotView& robot,
                      const MonitorOptions& display, CameraImages* images);

// The camera images on the GPU, for the snapshot they were made from.
struct CameraTextures {
  std::array<std::array<GlTexture, kCameraImageCount>, kMaxCameras> depth_dl_classes;
  CameraImages images;  // what was uploaded
  uint64_t seq = 0;
  bool valid = false;
  MonitorOptions display;
  double dl_threshold_m = 0.0;
};

struct DashboardState {
  ViewState view;
  ControlsState controls;
  CameraTextures textures;
  MonitorHistory history;  // every new snapshot drawn is recorded
  GlTexture course_map;    // a drive's, uploaded on its first frame
  const CourseMap* course_map_uploaded = nullptr;
};

// What the operator asked for in this frame.
struct DashboardActions {
  bool toggle_pause = false;
  bool step = false;
  std::optional<engine::ProcessingOptions> apply;  // validated by the engine when applied
  bool save_options = false;                       // controls.edit to controls.options_path
  bool load_options = false;                       // from controls.options_path into edit
  std::optional<std::string> scene;                // restart the simulated sensors in this scene
  std::optional<uint64_t> seek;                    // a replay: go on from this recorded cycle
  bool commit_floor = false;  // the wizard's models into the engine and controls.floor_model_path
};

inline constexpr int kDefaultCameraPanels = 2;
// Panels laid out on a display of `size` pixels, with `cameras` camera panels side by side, under
// a status bar `status_h` pixels high across the top.
struct DashboardLayout {
  cv::Rect2f status;
  std::vector<cv::Rect2f> cameras;  // one per camera, left to right in config order
  cv::Rect2f legend;
  cv::Rect2f top_down;
  cv::Rect2f plots;
  cv::Rect2f health;
  cv::Rect2f controls;
  cv::Rect2f drive;  // a drive's course map, between the cameras and the legend; else empty
};
DashboardLayout ComputeLayout(cv::Size2f size, int cameras = kDefaultCameraPanels,
                              bool drive = false, float status_h = 0.0f);

DashboardActions DrawDashboard(const DashboardInput& input, DashboardState* state);

}  // namespace tofguard::monitor
