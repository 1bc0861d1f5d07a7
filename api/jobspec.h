// From the API's JobSpec (and its JSON form, the case file) to a simulation::Case: every field
// validated before any work starts, errors naming the field path and the reason, defaults of
// docs/model.md filled in. Shared by the CLI's local runs and the daemon.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/profile/profile.h"
#include "sim/simulation/life.h"
#include "sim/simulation/simulation.h"
#include "wheelwear/v1/job.pb.h"

namespace wheelwear::api {

// Finds a profile by name (built-ins for local runs; the daemon adds its stored profiles).
using ProfileLookup =
    std::function<std::optional<profile::Profile>(const std::string& name, profile::ProfileKind)>;
ProfileLookup BuiltinProfiles();
// The built-ins, then what `find` gives for a name: a file beside a case, a profile stored in the
// daemon (its points as they are, of the kind asked for).
using ProfileFinder = std::function<std::optional<wheelwear::v1::Profile>(
    const std::string& name, wheelwear::v1::ProfileKind kind)>;
ProfileLookup BuiltinsThen(ProfileFinder find);
bool IsBuiltinProfile(const std::string& name);

// The case file: JSON in the protobuf mapping of wheelwear.v1.JobSpec (field names as in the
// .proto, e.g. speed_m_per_s, or their lowerCamelCase). Unknown fields are errors.
std::optional<std::string> ParseCaseJson(const std::string& json, wheelwear::v1::JobSpec* spec);

// A profile reference (a name the lookup knows, or inline points, validated) as a profile of
// `kind`; errors name `field`.
std::optional<std::string> ResolveProfile(const wheelwear::v1::ProfileRef& ref,
                                          profile::ProfileKind kind, const std::string& field,
                                          const ProfileLookup& lookup, profile::Profile* out);

// Every profile reference a spec holds, with its field path and kind: wheel_profile and
// rail_profile always, the set ones of wheel_profiles (wheel_profiles.lf, ...) and
// right_rail_profile. Whatever handles a spec's profiles (resolving, inlining, limits, which
// jobs use a profile) goes through this list.
template <class Ref>
struct SpecProfileOf {
  std::string field;
  profile::ProfileKind kind;
  Ref* ref;
  int own_wheel = -1;       // 0-3 (LF, RF, LR, RR) for wheel_profiles.*, else -1
  bool right_rail = false;  // right_rail_profile
};
using SpecProfile = SpecProfileOf<const wheelwear::v1::ProfileRef>;
std::vector<SpecProfile> SpecProfiles(const wheelwear::v1::JobSpec& spec);
// The same references, to change in place.
using MutableSpecProfile = SpecProfileOf<wheelwear::v1::ProfileRef>;
std::vector<MutableSpecProfile> SpecProfiles(wheelwear::v1::JobSpec* spec);

// The four profiles of a wheelset (left and right wheel, left and right rail), an unset right
// one being its left one; errors name the field (`left_wheel`, `right_rail`, ...).
std::optional<std::string> ResolveWheelsetProfiles(const wheelwear::v1::ProfileRef& left_wheel,
                                                   const wheelwear::v1::ProfileRef& right_wheel,
                                                   const wheelwear::v1::ProfileRef& left_rail,
                                                   const wheelwear::v1::ProfileRef& right_rail,
                                                   const ProfileLookup& lookup,
                                                   std::array<profile::Profile, 4>* out);

// EN 15302's European set-up (geometry::EuropeanTrackSetup: 1435 mm gauge measured 14 mm
// down, 1360 mm back to back, 460 mm wheels, the default 1:40 cant) as the API's track.
wheelwear::v1::TrackGeometry EuropeanTrackGeometry();

// The track of `g` over the defaults in `track` (unset fields keep them), validated; errors
// name "`field`.<its field>" (a case's track_geometry, a request's track).
std::optional<std::string> ToTrackSetup(const wheelwear::v1::TrackGeometry& g,
                                        const std::string& field, geometry::TrackSetup* track);

// The files a case names beside it read into its spec, so that the spec carries them itself:
// its route file (route.file, into its segments) and its measured track (track.measured.file,
// into its csv), relative to `case_dir`. Errors name the field and the file.
std::optional<std::string> InlineCaseFiles(const std::string& case_dir,
                                           wheelwear::v1::JobSpec* spec);

// The API's creep-force model as FASTSIM's correction (unset: the exact theory's); else
// "`field`: reason (got value)".
std::optional<std::string> ToFastsimCorrection(wheelwear::v1::CreepForceModel model,
                                               const std::string& field,
                                               contact::FastsimCorrection* out);

// Validates and converts. Empty on success; else "field.path: reason (got value)".
std::optional<std::string> ToCase(const wheelwear::v1::JobSpec& spec, const ProfileLookup& lookup,
                                  simulation::Case* out);

// A profile's kind between the API and the physics (unspecified: a wheel).
profile::ProfileKind KindFromProto(wheelwear::v1::ProfileKind kind);
wheelwear::v1::ProfileKind KindToProto(profile::ProfileKind kind);

// A wheel's maintenance measures between the API and the physics.
profile::WheelMeasures MeasuresFromProto(const wheelwear::v1::WheelMeasures& m);
void MeasuresToProto(const profile::WheelMeasures& from, wheelwear::v1::WheelMeasures* to);

// Profiles between the API and the physics (points as they are; kind as given).
profile::Profile ProfileFromProto(const wheelwear::v1::Profile& p, profile::ProfileKind kind);
wheelwear::v1::Profile ProfileToProto(const profile::Profile& p);

// A finished run as the API's Result (the daemon stores it; `wheelwear run` writes it as
// summary.json). Wheels are listed only for wear runs.
wheelwear::v1::Result ToResult(const simulation::CaseResult& r, bool wear);

// A wear run's depth along each wheel's profile by every law as the API's WearDepth messages,
// wheel by wheel and in element order, each holding at most `max_values` values (at least one
// element's).
std::vector<wheelwear::v1::WearDepth> ToWearDepth(const simulation::CaseResult& r,
                                                  size_t max_values);
// And back: checks that a message follows the ones before it in `depths` (its wheel's elements
// in order, every law's depth at each) and appends it. Empty on success, else what is wrong
// with the message.
std::optional<std::string> AddWearDepth(const wheelwear::v1::WearDepth& d,
                                        std::vector<wheelwear::v1::WearDepth>* depths);

// A life case's result: the nominal sample's steps, and each wheel's km to its first limit; and
// the whole Result of a life job (its status, reason and life).
wheelwear::v1::LifeResult ToLifeResult(const simulation::LifeResult& r);
wheelwear::v1::Result ToResult(const simulation::LifeResult& r);
// One step of a life as the API has it (without its profiles; its distance in km), and back.
wheelwear::v1::LifeStep ToLifeStep(const simulation::LifeStep& step);
simulation::LifeStep LifeStepFromProto(const wheelwear::v1::LifeStep& step);

}  // namespace wheelwear::api
