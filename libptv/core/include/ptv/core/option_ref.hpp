#pragma once
// How library messages name the settings that front ends take as options.
#include <functional>
#include <string>

namespace ptv {

/// How a message names a setting that front ends take as an option (a flag of
/// the `ptv` command, a keyword of the Python module): its key in backquotes,
/// option("exit_px") == "`exit_px`". The library never spells a front end's
/// syntax; each front end re-spells the references (spell_options) as it takes
/// them: the command "--exit-px", Python "exit_px=". A library user sees the key.
std::string option(const std::string& key);

/// `message` with each option reference (`key`, key of [a-z][a-z0-9_]*)
/// replaced by spell(key); other text unchanged.
std::string spell_options(const std::string& message, const std::function<std::string(const std::string&)>& spell);

}  // namespace ptv
