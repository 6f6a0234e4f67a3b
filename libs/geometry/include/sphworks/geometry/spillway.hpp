#pragma once
// The parametric ski-jump spillway (docs/spillway.md): reservoir floor, dam face, broad crest,
// straight chute, circular flip bucket ending at a lip angle, and two side walls, built as one
// solid with gmsh's OpenCASCADE kernel. Its own frame: x downstream, y across (the channel
// between y = 0 and y = width), z up; the reservoir floor at z = 0, the crest's upstream edge at
// x = 0. The case's scale, rotate and translate place it (scale: a Froude model, e.g. 1/20).
#include "sphworks/core/triangle_mesh.hpp"

#include "sphworks/io/case_file.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace sphworks::geometry {

struct SpillwayShape {
  double reservoir_length = 0;  ///< m upstream of the dam face (x from -reservoir_length)
  double crest_height = 0;      ///< m, crest above the reservoir floor
  double crest_length = 0;      ///< m, flat crest in the flow direction
  double chute_slope = 0;       ///< deg below horizontal
  double chute_length = 0;      ///< m along the slope
  double bucket_radius = 0;     ///< m
  double lip_angle = 0;         ///< deg above horizontal at the lip
  double width = 0;             ///< m between the side walls
  double wall_height = 0;       ///< m, side walls' top above the crest
  double wall_thickness = 0;    ///< m
  double base = 0;              ///< m, elevation of the solid's bottom (below the bucket)
};

/// Points of the profile in the (x, z) plane, for the post-processing and the docs.
struct SpillwayProfile {
  double crest_x0 = 0, crest_x1 = 0, crest_z = 0;  ///< the crest
  double bucket_start_x = 0, bucket_start_z = 0;   ///< end of the chute
  double centre_x = 0, centre_z = 0;               ///< the bucket's centre
  double lip_x = 0, lip_z = 0;                     ///< the lip
  double lowest_z = 0;                             ///< lowest point of the bucket
};

/// The profile of a shape; InputError (naming `place`) when the shape is impossible: a
/// non-positive length, angles out of range, the base not below the bucket.
SpillwayProfile spillway_profile(const SpillwayShape& s, const std::string& place);

/// The spillway's surface, meshed by gmsh with edge length `mesh_size` (m, in the own frame).
/// When `export_stem` is not empty, also writes export_stem.step (the OpenCASCADE solid) and
/// export_stem.stl (the triangles), in the own frame.
TriangleMesh spillway_mesh(const SpillwayShape& s, double mesh_size, const std::string& place,
                           const std::filesystem::path& export_stem = {});

/// The shape of the case's piece [geometry.NAME] (type spillway) from its keys; wall_thickness
/// defaults to 2 (layers + 1) dr and base to wall_thickness below the bucket (in the piece's
/// own frame, dr divided by its scale).
SpillwayShape spillway_shape_from_case(const io::CaseConfig& c, const std::string& name);

/// Where the spillway of [geometry.NAME] is in the case's frame (its scale, rotate and
/// translate applied), for the post-processing: the lip edge across the channel (its two
/// ends at the side walls' inner faces), the launch
/// direction (the bucket's tangent at the lip), the crest's mid point and the bucket's
/// lowest point at mid-width.
struct SpillwayLandmarks {
  std::vector<Vec3> lip;  ///< two ends of the lip edge
  Vec3 launch = Vec3::Zero();
  Vec3 crest = Vec3::Zero(), bucket_bottom = Vec3::Zero();
};
SpillwayLandmarks spillway_landmarks(const io::CaseConfig& c, const std::string& name);

}  // namespace sphworks::geometry
