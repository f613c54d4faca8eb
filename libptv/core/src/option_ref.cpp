#include "ptv/core/option_ref.hpp"

namespace ptv {

std::string option(const std::string& key) { return "`" + key + "`"; }

std::string spell_options(const std::string& message, const std::function<std::string(const std::string&)>& spell) {
  std::string out;
  std::size_t pos = 0;
  while (pos < message.size()) {
    const std::size_t open = message.find('`', pos);
    if (open == std::string::npos) break;
    std::size_t end = open + 1;
    const auto key_char = [&](std::size_t k) {
      const char c = message[k];
      return (c >= 'a' && c <= 'z') || (k > open + 1 && ((c >= '0' && c <= '9') || c == '_'));
    };
    while (end < message.size() && key_char(end)) ++end;
    if (end > open + 1 && end < message.size() && message[end] == '`') {
      out += message.substr(pos, open - pos) + spell(message.substr(open + 1, end - open - 1));
      pos = end + 1;
    } else {  // not a reference: keep the backquote, look on after it
      out += message.substr(pos, open + 1 - pos);
      pos = open + 1;
    }
  }
  return out + message.substr(pos);
}

}  // namespace ptv
