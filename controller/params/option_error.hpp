#pragma once
// The text of an error, safe for Boost.Program_options' errors whose option or value came from the user.
//
// Boost 1.74 builds such an error's text (error_with_option_name::what) by replacing each placeholder of its
// template ("%value%", "%canonical_option%", "%invalid_line%", ...) with its substitution until the placeholder
// no longer occurs. A substitution that holds its own placeholder (`--gamma %value%`, `mass_kg = %value%` in
// vehicle.ini) is therefore replaced without end, the text growing until memory runs out. errorText writes
// every '%' of the substitutions as "%25" first, so no placeholder can appear in them; the text is otherwise
// Boost's own.
#include <exception>
#include <string>

namespace eco::params {

// e.what(), or for a boost::program_options::error_with_option_name its text with the substitutions escaped.
std::string errorText(const std::exception& e);

}  // namespace eco::params
