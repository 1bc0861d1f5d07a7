// A profile file of any format (plain text, SIMPACK .prw/.prr, MiniProf .whl/.ban), found from
// its content, as a wheel and as a rail; one that reads is written back in every format and
// read again.
#include "fuzz/fuzz.h"
#include "sim/profile/formats.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace wheelwear;
  const std::string text = fuzz::Text(data, size);
  for (profile::ProfileKind kind : {profile::ProfileKind::kWheel, profile::ProfileKind::kRail}) {
    const profile::ParseResult r = profile::ParseProfile(text, kind, "fuzz", "fuzz");
    if (!r.profile) {
      fuzz::ExpectMessage(r.error, "ParseProfile");
      continue;
    }
    for (profile::ProfileFormat f :
         {profile::ProfileFormat::kText, profile::ProfileFormat::kSimpack,
          profile::ProfileFormat::kMiniProf}) {
      const profile::ParseResult again =
          profile::ParseProfile(profile::FormatProfile(*r.profile, f), kind, "again", "fuzz");
      if (!again.profile) {
        std::fprintf(stderr, "a profile read does not read again as %s: %s\n",
                     profile::FormatName(f), again.error.c_str());
        std::abort();
      }
    }
  }
  return 0;
}
