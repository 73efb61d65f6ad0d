#pragma once
// Small text helpers shared by the parsers and the apps' error messages.
#include <cstddef>
#include <string>

namespace torrt {

/// s without leading and trailing spaces, tabs and carriage returns.
std::string trimText(const std::string& s);
/// A printable, bounded rendering of a user value for one-line error messages: a UTF-8 byte-order
/// mark shows as "<UTF-8 BOM>", other bytes outside printable ASCII become '?', and more than
/// max_len characters end in "...".
std::string printableExcerpt(const std::string& s, std::size_t max_len = 40);
/// `text` without a leading UTF-8 byte-order mark (EF BB BF), which editors on Windows write.
std::string withoutBom(std::string text);

}  // namespace torrt
