#pragma once
// Base64 (RFC 4648, with padding), for the data: URIs that embed the report page's images.

#include <string>
#include <string_view>

namespace superz {

std::string Base64(std::string_view bytes);

}  // namespace superz
