// Small string helpers for messages: trimming, joining, "did you mean" suggestions.
#pragma once

#include <string>
#include <vector>

namespace burrow {

std::string Trim(const std::string& s);
std::string ToLower(std::string s);
std::string Join(const std::vector<std::string>& parts, const std::string& sep);
std::vector<std::string> Split(const std::string& s, char sep);
/// One number through a printf format, e.g. FormatNumber("%.3g", v).
std::string FormatNumber(const char* format, double v);
/// Levenshtein edit distance (for suggestions only).
int EditDistance(const std::string& a, const std::string& b);
/// "; did you mean \"x\"?" for the closest candidate within a small distance, else "".
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace burrow
