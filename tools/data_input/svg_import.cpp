#include "tools/data_input/svg_import.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>

#include "libcommon/error.hpp"

namespace offsetmesh::data_input {

namespace {

// Affine map [a c e; b d f]: (x, y) -> (a x + c y + e, b x + d y + f), SVG's matrix(a b c d e f).
struct Affine {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;
  Vec2 operator()(Vec2 p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
  Affine operator*(const Affine& o) const {  // this after o
    return {a * o.a + c * o.b, b * o.a + d * o.b, a * o.c + c * o.d, b * o.c + d * o.d, a * o.e + c * o.f + e,
            b * o.e + d * o.f + f};
  }
};

bool is_number_start(char ch) { return std::isdigit(static_cast<unsigned char>(ch)) || ch == '-' || ch == '+' || ch == '.'; }

// Reads numbers from SVG attribute text: separators are whitespace and commas; "1.5.5" is 1.5, .5.
class NumberScanner {
 public:
  NumberScanner(const std::string& text, std::size_t pos = 0) : s_(text), i_(pos) {}
  void skip_separators() {
    while (i_ < s_.size() && (std::isspace(static_cast<unsigned char>(s_[i_])) || s_[i_] == ',')) ++i_;
  }
  bool at_number() {
    skip_separators();
    return i_ < s_.size() && is_number_start(s_[i_]);
  }
  bool at_end() {
    skip_separators();
    return i_ >= s_.size();
  }
  char peek() { return i_ < s_.size() ? s_[i_] : '\0'; }
  char take() { return s_[i_++]; }
  std::size_t position() const { return i_; }
  double number(const std::string& where) {
    skip_separators();
    const std::size_t start = i_;
    if (i_ < s_.size() && (s_[i_] == '-' || s_[i_] == '+')) ++i_;
    bool dot = false, digits = false;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || (s_[i_] == '.' && !dot))) {
      if (s_[i_] == '.') dot = true; else digits = true;
      ++i_;
    }
    if (digits && i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      std::size_t j = i_ + 1;
      if (j < s_.size() && (s_[j] == '-' || s_[j] == '+')) ++j;
      if (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) {
        i_ = j;
        while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
      }
    }
    if (!digits) throw InputError(where + ": expected a number at character " + std::to_string(start));
    return std::stod(s_.substr(start, i_ - start));
  }
  bool flag(const std::string& where) {  // arc flags may be written without separators: "a1 1 0 011 1"
    skip_separators();
    if (i_ < s_.size() && (s_[i_] == '0' || s_[i_] == '1')) return s_[i_++] == '1';
    throw InputError(where + ": expected an arc flag 0 or 1 at character " + std::to_string(i_));
  }

 private:
  const std::string& s_;
  std::size_t i_;
};

Affine parse_transform(const std::string& text, const std::string& where) {
  Affine total;
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ',')) ++i;
    if (i >= text.size()) break;
    const std::size_t open = text.find('(', i), close = text.find(')', i);
    if (open == std::string::npos || close == std::string::npos || close < open)
      throw InputError(where + ": cannot read transform \"" + text + "\"");
    std::string name = text.substr(i, open - i);
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
    const std::string args_text = text.substr(open + 1, close - open - 1);
    NumberScanner scan(args_text);
    std::vector<double> args;
    while (scan.at_number()) args.push_back(scan.number(where + ": transform " + name));
    Affine m;
    const double deg = std::numbers::pi / 180;
    if (name == "matrix" && args.size() == 6) m = {args[0], args[1], args[2], args[3], args[4], args[5]};
    else if (name == "translate" && (args.size() == 1 || args.size() == 2)) m = {1, 0, 0, 1, args[0], args.size() == 2 ? args[1] : 0};
    else if (name == "scale" && (args.size() == 1 || args.size() == 2)) m = {args[0], 0, 0, args.size() == 2 ? args[1] : args[0], 0, 0};
    else if (name == "rotate" && (args.size() == 1 || args.size() == 3)) {
      const double c = std::cos(args[0] * deg), s = std::sin(args[0] * deg);
      m = {c, s, -s, c, 0, 0};
      if (args.size() == 3) m = Affine{1, 0, 0, 1, args[1], args[2]} * m * Affine{1, 0, 0, 1, -args[1], -args[2]};
    } else if (name == "skewX" && args.size() == 1) m = {1, 0, std::tan(args[0] * deg), 1, 0, 0};
    else if (name == "skewY" && args.size() == 1) m = {1, std::tan(args[0] * deg), 0, 1, 0, 0};
    else throw InputError(where + ": transform " + name + " with " + std::to_string(args.size()) + " arguments is not SVG");
    total = total * m;
    i = close + 1;
  }
  return total;
}

struct Element {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  bool closing = false, self_closing = false;
  std::size_t offset = 0;
  const std::string* attribute(const std::string& key) const {
    for (const auto& [k, v] : attributes)
      if (k == key) return &v;
    return nullptr;
  }
};

// The next start or end tag from `i`, skipping comments, declarations and text; false at the end.
bool next_element(const std::string& text, std::size_t& i, Element& element, const std::string& path) {
  while (true) {
    i = text.find('<', i);
    if (i == std::string::npos) return false;
    if (text.compare(i, 4, "<!--") == 0) {
      const std::size_t end = text.find("-->", i);
      require(end != std::string::npos, path + ": unterminated comment");
      i = end + 3;
      continue;
    }
    if (text.compare(i, 2, "<?") == 0 || text.compare(i, 2, "<!") == 0) {
      i = text.find('>', i);
      require(i != std::string::npos, path + ": unterminated declaration");
      continue;
    }
    break;
  }
  element = Element{};
  element.offset = i;
  ++i;
  if (i < text.size() && text[i] == '/') {
    element.closing = true;
    ++i;
  }
  const std::size_t name_start = i;
  while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) && text[i] != '>' && text[i] != '/') ++i;
  element.name = text.substr(name_start, i - name_start);
  if (const auto colon = element.name.find(':'); colon != std::string::npos) element.name = element.name.substr(colon + 1);
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size()) break;
    if (text[i] == '>') {
      ++i;
      return true;
    }
    if (text[i] == '/') {
      element.self_closing = true;
      ++i;
      continue;
    }
    const std::size_t key_start = i;
    while (i < text.size() && text[i] != '=' && !std::isspace(static_cast<unsigned char>(text[i])) && text[i] != '>') ++i;
    std::string key = text.substr(key_start, i - key_start);
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i < text.size() && text[i] == '=') {
      ++i;
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      require(i < text.size() && (text[i] == '"' || text[i] == '\''),
              path + ": attribute " + key + " at character " + std::to_string(key_start) + " has no quoted value");
      const char quote = text[i++];
      const std::size_t end = text.find(quote, i);
      require(end != std::string::npos, path + ": attribute " + key + " is not terminated");
      element.attributes.emplace_back(key, text.substr(i, end - i));
      i = end + 1;
    }
  }
  throw InputError(path + ": the element <" + element.name + "> at character " + std::to_string(element.offset) + " is not terminated");
}

std::string fill_rule_of(const Element& e) {
  if (const std::string* rule = e.attribute("fill-rule")) return *rule;
  if (const std::string* style = e.attribute("style")) {
    const auto at = style->find("fill-rule:");
    if (at != std::string::npos) {
      std::size_t i = at + 10;
      while (i < style->size() && std::isspace(static_cast<unsigned char>((*style)[i]))) ++i;
      return style->substr(i, style->compare(i, 7, "evenodd") == 0 ? 7 : 7);
    }
  }
  return "";
}

Vec2 flip(Vec2 p) { return {p.x, -p.y}; }

// SVG 1.1 appendix F.6.5: an elliptical arc from endpoint to centre parametrisation, as a curve
// of t in [0, 1] from p0 to p.
std::function<Vec2(double)> elliptical_arc(Vec2 p0, Vec2 p, double rx, double ry, double phi, bool large, bool sweep) {
  const double cp = std::cos(phi), sp = std::sin(phi);
  const double dx = (p0.x - p.x) / 2, dy = (p0.y - p.y) / 2;
  const double x1 = cp * dx + sp * dy, y1 = -sp * dx + cp * dy;
  const double lambda = x1 * x1 / (rx * rx) + y1 * y1 / (ry * ry);
  if (lambda > 1) {
    rx *= std::sqrt(lambda);
    ry *= std::sqrt(lambda);
  }
  const double num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
  const double den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
  double k = std::sqrt(std::fmax(0.0, num / den));
  if (large == sweep) k = -k;
  const double cx1 = k * rx * y1 / ry, cy1 = -k * ry * x1 / rx;
  const Vec2 centre{cp * cx1 - sp * cy1 + (p0.x + p.x) / 2, sp * cx1 + cp * cy1 + (p0.y + p.y) / 2};
  auto angle = [](double ux, double uy, double vx, double vy) { return std::atan2(ux * vy - uy * vx, ux * vx + uy * vy); };
  const double theta1 = angle(1, 0, (x1 - cx1) / rx, (y1 - cy1) / ry);
  double delta = angle((x1 - cx1) / rx, (y1 - cy1) / ry, (-x1 - cx1) / rx, (-y1 - cy1) / ry);
  if (!sweep && delta > 0) delta -= 2 * std::numbers::pi;
  if (sweep && delta < 0) delta += 2 * std::numbers::pi;
  return [=](double t) {
    const double a = theta1 + delta * t;
    if (t <= 0) return p0;
    if (t >= 1) return p;
    return Vec2{centre.x + rx * std::cos(a) * cp - ry * std::sin(a) * sp,
                centre.y + rx * std::cos(a) * sp + ry * std::sin(a) * cp};
  };
}

// Reads path data `d` command by command into pieces, mapped by `m` and then y-flipped.
class PathDataParser {
 public:
  PathDataParser(const std::string& d, const Affine& m, const std::string& where, std::vector<ImportedPiece>& pieces)
      : scan_(d), m_(m), where_(where), pieces_(pieces) {}

  void run() {
    while (!scan_.at_end()) {
      read_command();
      const bool rel = std::islower(static_cast<unsigned char>(command_));
      const char cmd = char(std::toupper(static_cast<unsigned char>(command_)));
      base_ = rel ? current_ : Vec2{0, 0};
      switch (cmd) {
        case 'M':
          current_ = start_ = point();
          command_ = rel ? 'l' : 'L';  // further pairs are linetos
          break;
        case 'L': line_to(point()); break;
        case 'H': line_to({(rel ? current_.x : 0) + scan_.number(where_), current_.y}); break;
        case 'V': line_to({current_.x, (rel ? current_.y : 0) + scan_.number(where_)}); break;
        case 'C':
        case 'S': cubic(cmd); break;
        case 'Q':
        case 'T': quadratic(cmd); break;
        case 'A': arc(); break;
        case 'Z': close(); break;
      }
      previous_ = cmd;
    }
  }

 private:
  // A command letter, or more numbers for the current command.
  void read_command() {
    if (!scan_.at_number()) {
      command_ = scan_.take();
      if (!std::strchr("MmLlHhVvCcSsQqTtAaZz", command_))
        throw InputError(where_ + ": unknown path command '" + std::string(1, command_) + "' at character " +
                         std::to_string(scan_.position() - 1));
    } else if (command_ == 0) {
      throw InputError(where_ + ": path data must start with a moveto (M or m)");
    }
  }

  Vec2 point() {
    const double x = scan_.number(where_), y = scan_.number(where_);
    return Vec2{base_.x + x, base_.y + y};
  }

  std::string name(const char* kind) { return where_ + " segment " + std::to_string(++segment_) + " (" + kind + ")"; }

  void add_line(Vec2 a, Vec2 b) {
    if (a == b) return;
    pieces_.push_back({std::make_shared<LineCurve>(flip(m_(a)), flip(m_(b))), name("line"), ""});
  }

  void add_curve(std::function<Vec2(double)> local, const char* kind) {
    auto eval = [m = m_, local](double t) { return flip(m(local(t))); };
    pieces_.push_back({std::make_shared<ParametricCurve>(eval, 0.0, 1.0), name(kind), ""});
  }

  void line_to(Vec2 p) {
    add_line(current_, p);
    current_ = p;
  }

  // The first control point of a smooth curve (S, T): the last one reflected, after a curve of
  // the same kind; else the current point.
  Vec2 reflected_control(char a, char b) const {
    return (previous_ == a || previous_ == b) ? Vec2{2 * current_.x - last_control_.x, 2 * current_.y - last_control_.y}
                                              : current_;
  }

  void cubic(char cmd) {
    const Vec2 c1 = cmd == 'C' ? point() : reflected_control('C', 'S');
    const Vec2 c2 = point(), p = point(), p0 = current_;
    add_curve([=](double t) {
      const double u = 1 - t;
      return Vec2{u * u * u * p0.x + 3 * u * u * t * c1.x + 3 * u * t * t * c2.x + t * t * t * p.x,
                  u * u * u * p0.y + 3 * u * u * t * c1.y + 3 * u * t * t * c2.y + t * t * t * p.y};
    }, "cubic Bezier");
    last_control_ = c2;
    current_ = p;
  }

  void quadratic(char cmd) {
    const Vec2 c = cmd == 'Q' ? point() : reflected_control('Q', 'T');
    const Vec2 p = point(), p0 = current_;
    add_curve([=](double t) {
      const double u = 1 - t;
      return Vec2{u * u * p0.x + 2 * u * t * c.x + t * t * p.x, u * u * p0.y + 2 * u * t * c.y + t * t * p.y};
    }, "quadratic Bezier");
    last_control_ = c;
    current_ = p;
  }

  void arc() {
    const double rx = std::fabs(scan_.number(where_)), ry = std::fabs(scan_.number(where_));
    const double phi = scan_.number(where_) * std::numbers::pi / 180;
    const bool large = scan_.flag(where_), sweep = scan_.flag(where_);
    const Vec2 p = point(), p0 = current_;
    current_ = p;
    if (p0 == p) return;
    if (rx == 0 || ry == 0) {
      add_line(p0, p);
      return;
    }
    add_curve(elliptical_arc(p0, p, rx, ry, phi, large, sweep), "elliptical arc");
  }

  void close() {
    add_line(current_, start_);
    current_ = start_;
    // Closepath takes no numbers; without this check the scanner would never move on.
    if (scan_.at_number())
      throw InputError(where_ + ": numbers after closepath (Z) at character " + std::to_string(scan_.position()));
  }

  NumberScanner scan_;
  const Affine& m_;
  const std::string& where_;
  std::vector<ImportedPiece>& pieces_;
  Vec2 current_{0, 0}, start_{0, 0}, last_control_{0, 0}, base_{0, 0};
  char command_ = 0, previous_ = 0;
  int segment_ = 0;
};

// Appends the closed subpaths of path data `d`, mapped by `m` and then y-flipped, as pieces.
void parse_path_data(const std::string& d, const Affine& m, const std::string& where, std::vector<ImportedPiece>& pieces) {
  PathDataParser(d, m, where, pieces).run();
}

}  // namespace

LoopImport import_svg(const std::string& path, const std::string& text) {
  std::vector<Affine> stack{Affine{}};
  std::vector<ImportedPiece> pieces;
  std::string rule;
  int path_count = 0;
  std::size_t i = 0;
  Element e;
  while (next_element(text, i, e, path)) {
    if (e.closing) {
      if (e.name == "g" || e.name == "svg" || e.name == "a") {
        require(stack.size() > 1, path + ": </" + e.name + "> at character " + std::to_string(e.offset) + " closes nothing");
        stack.pop_back();
      }
      continue;
    }
    const std::string where = path + ": <" + e.name + (e.attribute("id") ? " id=\"" + *e.attribute("id") + "\"" : "") + ">";
    Affine m = stack.back();
    if (const std::string* t = e.attribute("transform")) m = m * parse_transform(*t, where);
    if (e.name == "g" || e.name == "svg" || e.name == "a") {
      if (!e.self_closing) stack.push_back(m);
      continue;
    }
    if (e.name == "path") {
      ++path_count;
      const std::string* d = e.attribute("d");
      require(d != nullptr, where + " has no d attribute");
      if (rule.empty()) rule = fill_rule_of(e);
      parse_path_data(*d, m, where, pieces);
    }
  }
  require(path_count > 0, path + ": no <path> elements: draw the shape as paths (Inkscape: Path > Object to Path)");
  BoundingBox box;
  for (const ImportedPiece& p : pieces)
    for (Vec2 q : p.curve->extent_points()) box.add(q);
  require(!box.empty(), path + ": the paths hold no segments");
  const double tolerance = svg_relative_tolerance * std::fmax(box.largest_extent(), 1e-300);
  const FillRule fill = rule == "evenodd" ? FillRule::evenodd : FillRule::nonzero;
  return loop_import(build_loop_model(path, chain_loops(path, std::move(pieces), tolerance), fill));
}

}  // namespace offsetmesh::data_input
