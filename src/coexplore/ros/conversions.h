#pragma once
// ROS 1 messages <-> the engine's types, and nothing else: no node, no master,
// no parameters. Frames follow ROS: an optical frame has z forward, x right,
// y down (the engine's camera frame); a body frame x forward, z up;
// odometry twists are in the body (child) frame, trajectory velocities in the
// trajectory's (world) frame. Every function throws std::invalid_argument
// naming the field for a message it cannot convert.

#include <Eigen/Geometry>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <tf2/buffer_core.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <optional>
#include <span>
#include <string>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <vector>
#include <visualization_msgs/MarkerArray.h>

#include "coexplore/engine/explorer.h"
#include "coexplore/ros/live_explorer.h"

namespace coexplore::ros1 {

// ---- time ------------------------------------------------------------------

/// Seconds of a stamp (sec + nsec / 1e9).
double seconds(const ros::Time& stamp);
/// The stamp of t seconds (t >= 0, rounded to the nanosecond).
ros::Time stamp(double t);

// ---- depth images and cameras ---------------------------------------------

/// A depth image in metres from a 16UC1 (or mono16) image (times
/// `depth_scale`, metres per unit; 0 = no return) or a 32FC1 image in metres (NaN, inf or <= 0 =
/// no return), either byte order and any row step.
DepthImage depth_from_image(const sensor_msgs::Image& image, double depth_scale);
/// The image of `depth` as 32FC1 (metres) or 16UC1 (depth / depth_scale,
/// rounded; depths past the 16-bit range are no return).
sensor_msgs::Image image_from_depth(const DepthImage& depth, const std::string& encoding = "32FC1",
                                    double depth_scale = 0.001);
/// The camera of a CameraInfo: its size and K (fx, fy, cx, cy; zero skew),
/// with `configured`'s min and max range and downsampling. Distortion must be
/// zero (a depth image is rectified) and binning and ROI unused.
DepthCamera camera_from_info(const sensor_msgs::CameraInfo& info, const DepthCamera& configured);
/// The CameraInfo of `camera` (plumb_bob, zero distortion, P = [K | 0]).
sensor_msgs::CameraInfo info_from_camera(const DepthCamera& camera);
/// An Image with the camera that took it and the camera's pose: the engine's
/// frame at the image's stamp. The image must have the camera's size.
DepthFrame frame_from_image(const sensor_msgs::Image& image, const DepthCamera& camera,
                            const Eigen::Isometry3d& world_from_camera, double depth_scale);
/// An Image + CameraInfo pair with the camera's pose: the engine's frame.
/// The pair must have the same stamp and the image the camera's size.
DepthFrame frame_from_messages(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                               const Eigen::Isometry3d& world_from_camera, const DepthCamera& configured,
                               double depth_scale);

// ---- poses and robot state -------------------------------------------------

/// The isometry of a transform; the quaternion is normalised (it must be
/// finite and not zero).
Eigen::Isometry3d isometry(const geometry_msgs::Transform& transform);
/// The transform of an isometry (its rotation block must be a rotation).
geometry_msgs::Transform transform(const Eigen::Isometry3d& pose);
/// A frame id as tf2 names it: without the leading '/' of tf1's names (tf2
/// strips it from the transforms it receives and refuses it in a lookup).
std::string tf2_frame_id(const std::string& frame_id);
/// The transform target <- source at `stamp` if tf2 holds it. tf2 reads stamp
/// 0 as "the latest", so a frame stamped 0 takes the transform at 0 (from 1 ns
/// later when a later one exists), never a later one.
std::optional<geometry_msgs::TransformStamped> transform_at(const tf2::BufferCore& tf, const std::string& target,
                                                            const std::string& source, const ros::Time& stamp);
/// Heading about z of a level body with this orientation, and back.
double yaw_of(const geometry_msgs::Quaternion& q);
geometry_msgs::Quaternion quaternion_of_yaw(double yaw);

/// The robot's state from odometry: position, yaw, body-frame forward speed,
/// vertical speed and yaw rate (accelerations are not in the message: 0).
RobotState state_from_odometry(const nav_msgs::Odometry& odometry);
/// Odometry of a state at `stamp`, pose in `world_frame`, twist in `body_frame`.
nav_msgs::Odometry odometry_from_state(const RobotState& state, const ros::Time& stamp,
                                       const std::string& world_frame, const std::string& body_frame);

// ---- plans -----------------------------------------------------------------

/// The chosen primitive's samples (plan.trajectory) as a Path in `frame`,
/// each pose stamped with its sample's time.
nav_msgs::Path path_from_plan(const Plan& plan, const std::string& frame);
/// The same samples as a one-joint MultiDOFJointTrajectory stamped at the plan
/// time: per point the body pose (position, yaw), the world-frame velocity
/// and yaw rate, and the world-frame acceleration and yaw acceleration.
trajectory_msgs::MultiDOFJointTrajectory trajectory_from_plan(const Plan& plan, const std::string& frame,
                                                              const std::string& joint);
/// The states of a trajectory (times = header stamp + time_from_start), e.g.
/// to fly it: v_x and a_x along the heading,
/// v_z and a_z vertical, yaw rate and yaw acceleration from the angular parts.
/// Throws for a point without exactly one transform and one velocity, or
/// times going back.
std::vector<TimedState> states_from_trajectory(const trajectory_msgs::MultiDOFJointTrajectory& trajectory);
/// One line strip per candidate (namespace "candidates", id = index): the
/// chosen one wide, feasible ones coloured by score from blue (lowest) to red
/// (highest), grey when infeasible; after a DELETEALL marker.
visualization_msgs::MarkerArray candidate_markers(const PlanResult& result, const std::string& frame,
                                                  const ros::Time& stamp);

// ---- point clouds ----------------------------------------------------------

/// An unordered cloud of float32 x, y, z.
sensor_msgs::PointCloud2 cloud_from_points(std::span<const Eigen::Vector3f> points, const std::string& frame,
                                           const ros::Time& stamp);
/// The x, y, z float32 fields of a cloud, in order.
std::vector<Eigen::Vector3f> points_from_cloud(const sensor_msgs::PointCloud2& cloud);

}  // namespace coexplore::ros1
