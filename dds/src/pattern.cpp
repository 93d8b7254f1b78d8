// Deterministic per-(type, index) patterns: each field gets its own value so a
// swapped, truncated or mis-mapped field is caught. Every field is filled
// through the IDL's field visitor, so a new field is covered without an edit
// here; only the fields with a meaning (key, index, valid counts) are set by
// name afterwards.
#include "kairos/dds/pattern.hpp"

#include <optional>
#include <type_traits>

namespace kairos::dds::pattern {
namespace {

template <class T> struct IsArray : std::false_type {};
template <class T, std::size_t N> struct IsArray<std::array<T, N>> : std::true_type {};
template <class T> struct IsText : std::false_type {};
template <std::size_t N> struct IsText<std::array<char, N>> : std::true_type {};

// Field value generator: each call yields a new value, distinct from the
// previous ones of the sample (doubles exactly representable).
struct Gen {
  std::uint64_t index;
  std::uint64_t field = 0;

  template <class T> void value(T& x) {
    ++field;
    if constexpr (std::is_same_v<T, bool>) {
      x = ((index + field) & 1u) != 0;
    } else if constexpr (std::is_floating_point_v<T>) {
      x = static_cast<T>(static_cast<double>(index % 1'000'000) * 1024.0 + static_cast<double>(field) * 0.5 + 0.0625);
    } else if constexpr (std::is_same_v<T, char>) {
      x = static_cast<char>('!' + (index + field) % 94);  // printable ASCII, never NUL
    } else if constexpr (std::is_signed_v<T>) {
      x = static_cast<T>(static_cast<std::int64_t>(index) * 1'000'003LL + static_cast<std::int64_t>(field) - 500);
    } else {
      static_assert(std::is_unsigned_v<T>, "pattern: a wire field of a type Gen does not know");
      x = static_cast<T>(index * 131u + field * 7u);
    }
  }

  template <class T> void fill(T& x) {
    if constexpr (msg::kIsMessage<T>) {
      msg::for_each_field(x, [&](auto, auto& member) { fill(member); });
    } else if constexpr (IsText<T>::value) {
      // Text: NUL-terminated and as long as it can be, so truncation and offsets show.
      for (auto& c : x) value(c);
      x.back() = '\0';
    } else if constexpr (IsArray<T>::value) {
      for (auto& e : x) fill(e);
    } else {
      value(x);
    }
  }
};

template <class T> void fill_all(T& m, std::uint64_t index) { Gen{index}.fill(m); }

std::uint32_t key_of(std::uint64_t index, std::uint32_t n_keys) {
  return static_cast<std::uint32_t>(index % (n_keys == 0 ? 1u : n_keys));
}

// Path of the first leaf where a and b differ, relative to a ("" for a leaf
// itself); nullopt when they are equal.
template <class T> std::optional<std::string> first_difference(const T& a, const T& b) {
  if constexpr (msg::kIsMessage<T>) {
    std::optional<std::string> found;
    msg::for_each_field(a, [&](auto field, const auto& x) {
      if (found) return;
      if (auto d = first_difference(x, b.*decltype(field)::member)) found = "." + std::string(field.name) + *d;
    });
    return found;
  } else if constexpr (IsArray<T>::value) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (auto d = first_difference(a[i], b[i])) return "[" + std::to_string(i) + "]" + *d;
    return std::nullopt;
  } else {
    if (a == b) return std::nullopt;
    return std::string();
  }
}

template <class T> std::string check(const T& m, std::uint32_t n_keys, const char* what) {
  const auto expect = make<T>(index_of(m), n_keys);
  const auto d = first_difference(m, expect);
  if (!d) return {};
  return std::string(what) + " #" + std::to_string(index_of(m)) + ": field " + d->substr(1) +
         " differs from the pattern";
}

}  // namespace

void fill(msg::VehicleState& m, std::uint64_t index, std::uint32_t n_keys) {
  fill_all(m, index);
  m.id = key_of(index, n_keys);
  m.step = index;
}

void fill(msg::Command& m, std::uint64_t index, std::uint32_t n_keys) {
  fill_all(m, index);
  m.id = key_of(index, n_keys);
  m.step = index;
}

void fill(msg::Plan& m, std::uint64_t index, std::uint32_t n_keys) {
  fill_all(m, index);
  m.vehicle_id = key_of(index, n_keys);
  m.plan_id = static_cast<std::uint32_t>(index);
  m.n_phases = static_cast<std::uint8_t>(1 + index % msg::Plan::kMaxPhases);
}

void fill(msg::SwarmState& m, std::uint64_t index, std::uint32_t n_keys) {
  fill_all(m, index);
  m.chunk = key_of(index, n_keys);
  m.step = index;
  m.count = static_cast<std::uint32_t>(1 + index % msg::SwarmState::kChunk);
}

void fill(msg::AgentStatus& m, std::uint64_t index, std::uint32_t n_keys) {
  fill_all(m, index);
  m.id = key_of(index, n_keys);
  m.step = index;
  m.phase = static_cast<std::uint8_t>(index % 5);
}

void fill(msg::TargetFix& m, std::uint64_t index, std::uint32_t n_keys) {
  fill_all(m, index);
  m.target = key_of(index, n_keys);
  m.step = index;
}

std::uint64_t index_of(const msg::VehicleState& m) { return m.step; }
std::uint64_t index_of(const msg::Command& m) { return m.step; }
std::uint64_t index_of(const msg::Plan& m) { return m.plan_id; }
std::uint64_t index_of(const msg::SwarmState& m) { return m.step; }
std::uint64_t index_of(const msg::AgentStatus& m) { return m.step; }
std::uint64_t index_of(const msg::TargetFix& m) { return m.step; }

std::string mismatch(const msg::VehicleState& m, std::uint32_t k) { return check(m, k, "VehicleState"); }
std::string mismatch(const msg::Command& m, std::uint32_t k) { return check(m, k, "Command"); }
std::string mismatch(const msg::Plan& m, std::uint32_t k) { return check(m, k, "Plan"); }
std::string mismatch(const msg::SwarmState& m, std::uint32_t k) { return check(m, k, "SwarmState"); }
std::string mismatch(const msg::AgentStatus& m, std::uint32_t k) { return check(m, k, "AgentStatus"); }
std::string mismatch(const msg::TargetFix& m, std::uint32_t k) { return check(m, k, "TargetFix"); }

}  // namespace kairos::dds::pattern
