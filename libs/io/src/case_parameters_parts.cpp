// The spillway's and the run summary's keys of the parameter table (case_parameters.cpp holds
// the rest and the order). Units: SI; "deg" degrees.
#include "case_parameters_parts.hpp"

#include <string>

namespace sphworks::io::detail {

using T = ParamType;
using P = ParamSpec;

// Its own frame: x downstream, z up, the reservoir floor at z = 0.
void spillway_keys(ParameterTable& t) {
  const auto len = [&](const char* k, const char* help) {
    t.add(P(std::string("geometry.*.") + k, T::Real, "m", help).above(0));
  };
  len("reservoir_length", "`spillway`: length of the reservoir floor upstream of the dam face.");
  len("crest_height", "`spillway`: crest elevation above the reservoir floor.");
  len("crest_length", "`spillway`: length of the flat crest in the flow direction.");
  t.add(P("geometry.*.chute_slope", T::Real, "deg", "`spillway`: chute angle below horizontal.")
            .above(0)
            .below(80));
  len("chute_length", "`spillway`: chute length along its slope.");
  len("bucket_radius", "`spillway`: radius of the flip bucket, tangent to the chute.");
  t.add(P("geometry.*.lip_angle", T::Real, "deg", "`spillway`: bucket lip angle above horizontal.")
            .at_least(0)
            .at_most(60));
  len("width", "`spillway`: channel width between the side walls.");
  len("wall_height", "`spillway`: height of the side walls' top above the crest.");
  len("wall_thickness",
      "`spillway`: thickness of the side walls and of the solid under the profile; default "
      "2 (layers + 1) dr, room for the fictitious layers of both faces of a side wall.");
  t.add(P("geometry.*.base", T::Real, "m",
          "`spillway`: elevation of the solid's bottom; default wall_thickness below the "
          "bucket's lowest point."));
}

void post_summary_section(ParameterTable& t) {
  t.add(P("post.summary.spillway", T::String, "",
          "sph-post summary: the [geometry.NAME] of type spillway whose crest elevation and "
          "width give the head over the crest and the discharge coefficient."));
  t.add(P("post.summary.head_probe", T::String, "",
          "sph-post summary: a height probe upstream of the crest: the head over the crest, and "
          "the quasi-steady window where it varies by at most head_variation."));
  t.add(P("post.summary.section", T::String, "",
          "sph-post summary: a [post.section.NAME] whose discharge (sph-post discharge) is "
          "averaged over the window."));
  t.add(P("post.summary.jet", T::String, "",
          "sph-post summary: a [post.jet.NAME] whose throw distance, landing centroid and "
          "take-off (sph-post jet) are averaged, with the ballistic range at the lip's angle."));
  t.add(P("post.summary.pressure_probes", T::StringList, "",
          "sph-post summary: pressure probes whose maximum and minimum are reported.")
            .defaults_to("[]"));
  t.add(P("post.summary.head_variation", T::Real, "",
          "sph-post summary: the quasi-steady window's bound on (max - min) / mean of the head "
          "over the crest.")
            .above(0)
            .defaults_to("0.02"));
  t.add(P("post.summary.min_window", T::Real, "s",
          "sph-post summary: the shortest stretch that counts as a quasi-steady window.")
            .above(0)
            .defaults_to("1.0"));
}

}  // namespace sphworks::io::detail
