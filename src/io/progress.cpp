#include "snakesim/io/progress.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace snakesim {

std::optional<ProgressMode> progressModeByName(const std::string& name) {
  if (name == "auto") return ProgressMode::Auto;
  if (name == "always") return ProgressMode::Always;
  if (name == "never") return ProgressMode::Never;
  return std::nullopt;
}

ProgressOutput progressOutput(ProgressMode mode, double interval_s, bool stderr_is_terminal) {
  ProgressOutput o;
  o.interval_s = interval_s;
  switch (mode) {
    case ProgressMode::Never: break;
    case ProgressMode::Auto:
      o.style = stderr_is_terminal ? ProgressOutput::Style::Terminal : ProgressOutput::Style::Lines;
      break;
    case ProgressMode::Always:
      o.style = ProgressOutput::Style::Lines;
      o.ends = true;
      break;
  }
  return o;
}

ProgressPrinter::ProgressPrinter(ProgressOutput output, std::FILE* to)
    : out_(output), to_(to), last_(std::chrono::steady_clock::now()) {}

void ProgressPrinter::print(const std::string& text) {
  if (out_.style == ProgressOutput::Style::Terminal) {
    // redraw in place, blanking what is left of a longer line
    const size_t pad = shown_ > text.size() ? shown_ - text.size() : 0;
    std::fprintf(to_, "\r%s%s", text.c_str(), std::string(pad, ' ').c_str());
    shown_ = text.size();
  } else {
    std::fprintf(to_, "%s\n", text.c_str());
  }
  std::fflush(to_);
  printed_ = true;
  last_text_ = text;
}

void ProgressPrinter::update(const std::string& text) {
  if (finished_ || out_.style == ProgressOutput::Style::None) return;
  if (out_.style == ProgressOutput::Style::Terminal) return print(text);
  // Lines: the first line at once with `ends`, then one per interval
  const auto now = std::chrono::steady_clock::now();
  if ((out_.ends && !printed_) || std::chrono::duration<double>(now - last_).count() >= out_.interval_s) {
    print(text);
    last_ = now;
  }
}

void ProgressPrinter::finish(const std::string& text, bool clear) {
  if (finished_ || out_.style == ProgressOutput::Style::None) return;
  finished_ = true;
  // a terminal: the line wiped (if one is shown), or the last state kept on its own line
  if (out_.style == ProgressOutput::Style::Terminal) {
    const size_t pad = shown_ > text.size() ? shown_ - text.size() : 0;
    if (clear && printed_) std::fprintf(to_, "\r%s\r", std::string(shown_, ' ').c_str());
    else if (!clear) std::fprintf(to_, "\r%s%s\n", text.c_str(), std::string(pad, ' ').c_str());
    std::fflush(to_);
    return;
  }
  // (not the line just printed again)
  if ((printed_ || out_.ends) && text != last_text_) print(text);
}

std::string clockText(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  return s >= 3600 ? fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60)
                   : fmt::format("{}:{:02d}", s / 60, s % 60);
}

}  // namespace snakesim
