// A user's token quoted in a message, cut to a readable length: a bad 3 MB CSV cell or a 1 MB
// DDS joint name must give one short line, not echo the whole token once per sample.
#pragma once

#include <string>
#include <string_view>

namespace helix {

inline constexpr size_t kQuotedTokenMaxChars = 80;

// 'token' when it is short; 'its first 80 characters...' (N characters) otherwise.
inline std::string quoted_token(std::string_view token) {
  if (token.size() <= kQuotedTokenMaxChars) return "'" + std::string(token) + "'";
  return "'" + std::string(token.substr(0, kQuotedTokenMaxChars)) + "...' (" + std::to_string(token.size()) +
         " characters)";
}

}  // namespace helix
