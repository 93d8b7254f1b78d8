// Vendor selection and the participant factory (dispatch to built backends).
#include <cstdlib>

#include "kairos/dds/backend.hpp"
#include "kairos/dds/dds.hpp"

namespace kairos::dds {

std::vector<Vendor> available_vendors() {
  std::vector<Vendor> v;
#ifdef KAIROS_DDS_HAVE_CYCLONE
  v.push_back(Vendor::Cyclone);
#endif
#ifdef KAIROS_DDS_HAVE_FASTDDS
  v.push_back(Vendor::FastDds);
#endif
  return v;
}

static std::string available_list() {
  std::string s;
  for (Vendor v : available_vendors()) s += (s.empty() ? "" : ", ") + std::string(to_string(v));
  return s.empty() ? std::string("none") : s;
}

Vendor resolve_vendor(const std::string& cli_value) {
  std::string name = cli_value;
  if (name.empty()) {
    const char* env = std::getenv("KAIROS_DDS");
    if (env != nullptr && *env != '\0') name = env;
  }
  if (name.empty()) name = "cyclone";
  const auto v = parse_vendor(name);
  const auto avail = available_vendors();
  if (!v) throw Error("unknown DDS vendor '" + name + "': available: " + available_list() + " (use --dds or KAIROS_DDS)");
  for (Vendor a : avail)
    if (a == *v) return *v;
  throw Error("DDS vendor '" + name + "' is not built in: available: " + available_list() +
              " (use --dds or KAIROS_DDS)");
}

std::unique_ptr<Participant> make_participant(Vendor vendor, int domain_id, const ParticipantOptions& options) {
  validate_domain_id(domain_id);
  switch (vendor) {
    case Vendor::Cyclone:
#ifdef KAIROS_DDS_HAVE_CYCLONE
      return cyclone::make_participant(domain_id, options);
#else
      break;
#endif
    case Vendor::FastDds:
#ifdef KAIROS_DDS_HAVE_FASTDDS
      return fastdds::make_participant(domain_id, options);
#else
      break;
#endif
  }
  (void)options;
  throw Error(std::string("DDS vendor '") + to_string(vendor) + "' is not built in: available: " + available_list());
}

}  // namespace kairos::dds
