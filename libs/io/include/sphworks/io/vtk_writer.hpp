#pragma once
// VTK XML files for ParaView (docs/file-format.md, "VTK files"). VTK itself stays inside
// src/vtk_writer.cpp: its headers are slow to compile and no caller needs them.
//
// Point coordinates are the particles' LOCAL positions (as stored in the particle file); the
// local origin travels as field data "local_origin", so absolute = local_origin + position.
// Both writers write to a temporary name and rename (AtomicFile): ParaView never sees a
// half-written file.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"

#include <filesystem>

class vtkPolyData;

namespace sphworks::io {

/// Writes the owned particles of `p` as a .vtu: one VTK_VERTEX cell per particle, every
/// registry field as point data (3-component arrays for vectors), binary appended. Field data:
/// local_origin (3 doubles), dr, TimeValue (ParaView's time), step, case_name, crs, creator.
void write_particles_vtu(const std::filesystem::path& path, const ParticleSet& p,
                         const ParticleMetadata& meta);

/// Writes every body's triangles into one .vtp: cell data "body" (index into the set's bodies)
/// and "normal" (unit, right-hand rule, into the fluid); field data "body_names",
/// "fluid_side", local_origin, dr, case_name, crs.
void write_surfaces_vtp(const std::filesystem::path& path, const SurfaceSet& s);

/// Writes any PolyData as a .vtp, atomically, the way every sphworks VTK file is written: raw
/// binary appended data, 64-bit headers, zlib when `compress` (worth it for long, smooth
/// series such as pressure maps). An error VTK reports becomes an Error naming the file.
void write_polydata_vtp(const std::filesystem::path& path, vtkPolyData* poly,
                        bool compress = false);

}  // namespace sphworks::io
