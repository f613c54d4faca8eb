#pragma once
// Overlays: a frame with its detections drawn, for a person to check detection.
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

#include "ptv/core/tables.hpp"

namespace ptv::pipeline {

/// 8-bit BGR copy of a single-channel frame (16-bit scaled by its own maximum)
/// with each detection's circle (green: quality >= 0.6, yellow below) and centre.
cv::Mat draw_overlay(const cv::Mat& image, const std::vector<Detection>& detections);

/// draw_overlay written as PNG; throws InputError naming the file on failure.
void write_overlay(const std::filesystem::path& png, const cv::Mat& image, const std::vector<Detection>& detections);

}  // namespace ptv::pipeline
