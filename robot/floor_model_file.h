// Floor model files: what `tofguard calibrate-floor --out FILE` writes and `run` loads through
// the robot config's `floor_calibration.file`. YAML, one entry per camera with the key it was
// made with (camera, sensor id, resolution, mount, integration time, modulation) and the
// per-pixel mean floor reading and its sd, one image row per line, ".nan" for pixels that
// never gave a valid floor reading; optionally the reliable readings' sd and mean dL, and the
// mean log amplitude per pixel with the camera's amplitude slope (nodes::FloorModel).
#pragma once

#include <array>
#include <string>

#include "engine/config.h"
#include "nodes/floor_calibration.h"

namespace tofguard::robot {

// Writes the models of both cameras to `path`; `note` becomes a comment (where it was made).
// Throws ConfigError if the file cannot be written.
void SaveFloorModels(const engine::FloorModels& models, const std::string& path,
                     const std::string& note);

// Reads `path` and returns, for each configured camera, its model. Refused with a ConfigError
// naming the file (and line) when the file is malformed, has no model for a camera, or a
// model's key does not match the configured camera (another camera, resolution, mount or
// integration time): a model made for other conditions would misclassify silently.
engine::FloorModels LoadFloorModels(const std::string& path, const engine::RobotConfig& config);

}  // namespace tofguard::robot
