// The size-checked YAML document of a scene (see yaml_document.hpp).

#include "io/yaml_document.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <sstream>
#include <unordered_map>
#include <vector>

#include <tandem/core/error.hpp>

namespace tandem::io_detail {
namespace {

/// What an anchored node stands for wherever an alias repeats it.
struct Subtree {
  long nodes = 0;  ///< the node and everything below it, aliases expanded
  int depth = 0;   ///< levels of lists and mappings, 0 for a scalar
};

/// An open list or mapping.
struct Collection {
  bool is_map = false;
  long children = 0;      ///< complete children so far (a mapping counts its keys and values)
  std::string last_key;   ///< the key of the value being read (mappings)
  YAML::anchor_t anchor = YAML::NullAnchor;
  long nodes_before = 0;  ///< the document's node count before this collection
  int child_depth = 0;    ///< the deepest child so far
};

/// Counts nodes and depth from yaml-cpp's events, without building nodes; throws at the first
/// node past a limit, naming its key path.
class LimitChecker : public YAML::EventHandler {
 public:
  LimitChecker(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  int documents() const { return documents_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    // yaml-cpp 0.7 starts a new empty document at a token no rule consumes (a `,` at the top
    // level) and never moves past it: two documents starting at one place are that loop.
    if (documents_ > 0 && mark.pos == last_document_start_) throw YAML::ParserException(mark, unexpected_at(mark));
    ++documents_;
    last_document_start_ = mark.pos;
    anchors_.clear();
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark&, YAML::anchor_t anchor) override { add_leaf(anchor); }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    add_leaf(anchor, &value);
  }
  void OnAlias(const YAML::Mark&, YAML::anchor_t anchor) override;

  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(false, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(true, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  std::string unexpected_at(const YAML::Mark& mark) const;
  /// The key path of the node being read: `robots[1].arm`, or "(top level)".
  std::string path() const;
  [[noreturn]] void fail(const std::string& expected, const std::string& got) const {
    throw Error(source_ + ": " + path() + ": expected " + expected + ", got " + got);
  }
  void count(long nodes, const char* what);
  void check_depth(int depth, const char* what) const;
  void add_leaf(YAML::anchor_t anchor, const std::string* value = nullptr);
  /// Ends a child of the innermost collection (a mapping's key when `key` is given).
  void child_done(int depth, const std::string* key);
  void open(bool is_map, YAML::anchor_t anchor);
  void close();

  const std::string& text_;
  const std::string& source_;
  int documents_ = 0;
  int last_document_start_ = 0;  // Mark::pos of the last document's first token
  long nodes_ = 0;  // over all documents: a stream of many small ones is bounded too
  std::vector<Collection> open_;
  std::unordered_map<YAML::anchor_t, Subtree> anchors_;  // complete anchored nodes only
};

std::string LimitChecker::unexpected_at(const YAML::Mark& mark) const {
  const bool printable = mark.pos >= 0 && static_cast<std::size_t>(mark.pos) < text_.size() &&
                         text_[mark.pos] > ' ' && text_[mark.pos] < 127;
  return printable ? std::string("unexpected '") + text_[mark.pos] + "'" : std::string("unexpected token");
}

std::string LimitChecker::path() const {
  std::string text;
  for (const Collection& c : open_) {
    if (!c.is_map) {
      text += "[" + std::to_string(c.children) + "]";
    } else if (c.children % 2 == 1) {  // reading a value: name its key
      text += (text.empty() ? "" : ".") + c.last_key;
    }
  }
  return text.empty() ? "(top level)" : text;
}

void LimitChecker::count(long nodes, const char* what) {
  // nodes <= kMaxYamlNodes (a subtree is part of a counted document), so the sum cannot overflow.
  if (nodes_ + nodes > kMaxYamlNodes) {
    fail("at most " + std::to_string(kMaxYamlNodes) + " YAML nodes (aliases counted as expanded)",
         std::to_string(nodes_ + nodes) + " at this " + what);
  }
  nodes_ += nodes;
}

void LimitChecker::check_depth(int depth, const char* what) const {
  if (depth > kMaxYamlDepth) {
    fail("at most " + std::to_string(kMaxYamlDepth) + " levels of nested lists and mappings",
         std::to_string(depth) + " levels at this " + what);
  }
}

void LimitChecker::OnAlias(const YAML::Mark&, YAML::anchor_t anchor) {
  const auto found = anchors_.find(anchor);
  // yaml-cpp refuses aliases of unknown anchors itself, so a missing one is still open.
  if (found == anchors_.end()) fail("an alias of a complete node", "an alias inside its own anchor (endless nesting)");
  const Subtree& repeated = found->second;
  check_depth(static_cast<int>(open_.size()) + repeated.depth, "alias");
  count(repeated.nodes, "alias");
  child_done(repeated.depth, nullptr);
}

void LimitChecker::add_leaf(YAML::anchor_t anchor, const std::string* value) {
  count(1, "node");
  if (anchor != YAML::NullAnchor) anchors_[anchor] = Subtree{1, 0};
  child_done(0, value);
}

void LimitChecker::child_done(int depth, const std::string* key) {
  if (open_.empty()) return;
  Collection& parent = open_.back();
  if (parent.is_map && parent.children % 2 == 0) parent.last_key = key ? *key : "?";  // a key that is no string
  parent.child_depth = std::max(parent.child_depth, depth);
  ++parent.children;
}

void LimitChecker::open(bool is_map, YAML::anchor_t anchor) {
  check_depth(static_cast<int>(open_.size()) + 1, is_map ? "mapping" : "list");
  const long before = nodes_;
  count(1, is_map ? "mapping" : "list");
  open_.push_back(Collection{is_map, 0, "", anchor, before, 0});
}

void LimitChecker::close() {
  const Collection done = open_.back();
  open_.pop_back();
  const Subtree subtree{nodes_ - done.nodes_before, done.child_depth + 1};
  if (done.anchor != YAML::NullAnchor) anchors_[done.anchor] = subtree;
  child_done(subtree.depth, nullptr);
}

void check_limits(const std::string& text, const std::string& source_name) {
  check_scene_size(text.size(), source_name);
  std::istringstream in(text);
  YAML::Parser parser(in);
  LimitChecker checker(text, source_name);
  while (parser.HandleNextDocument(checker)) {
  }
  if (checker.documents() != 1) {
    throw Error(source_name + ": (top level): expected exactly one YAML document, got " +
                std::to_string(checker.documents()));
  }
}

}  // namespace

void check_scene_size(std::uintmax_t bytes, const std::string& source_name) {
  if (bytes > kMaxSceneBytes) {
    throw Error(source_name + ": (top level): expected a scene of at most " + std::to_string(kMaxSceneBytes >> 20) +
                " MiB, got " + std::to_string(bytes) + " bytes");
  }
}

YAML::Node load_yaml_document(const std::string& text, const std::string& source_name) {
  try {
    check_limits(text, source_name);
    return YAML::Load(text);  // the one document, known to be within the limits
  } catch (const YAML::Exception& e) {
    throw Error(source_name + ": line " + std::to_string(e.mark.line + 1) + ", column " +
                std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
}

}  // namespace tandem::io_detail
