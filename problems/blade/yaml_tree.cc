#include "problems/blade/yaml_tree.h"

#include <yaml.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string>

namespace bladepath::yaml {

Kind Node::kind() const {
  return index_ == kNone ? Kind::kUndefined : tree_->items_[index_].kind;
}

std::string_view Node::Scalar() const {
  if (!IsScalar()) return {};
  const Tree::Item& it = tree_->items_[index_];
  return std::string_view(tree_->arena_.data() + it.first, it.count);
}

const char* Node::c_str() const {
  if (!IsScalar()) return "";
  return tree_->arena_.data() + tree_->items_[index_].first;
}

std::size_t Node::size() const {
  switch (kind()) {
    case Kind::kSequence:
      return tree_->items_[index_].count;
    case Kind::kMap:
      return tree_->items_[index_].count / 2;
    default:
      return 0;
  }
}

Node Node::operator[](std::size_t i) const {
  if (!IsSequence() || i >= size()) return Node(tree_, kNone);
  return Node(tree_, tree_->children_[tree_->items_[index_].first + i]);
}

Node Node::operator[](std::string_view key) const {
  if (!IsMap()) return Node(tree_, kNone);
  const Tree::Item& it = tree_->items_[index_];
  for (std::uint32_t k = 0; k < it.count; k += 2) {
    const Node n(tree_, tree_->children_[it.first + k]);
    if (n.IsScalar() && n.Scalar() == key) {
      return Node(tree_, tree_->children_[it.first + k + 1]);
    }
  }
  return Node(tree_, kNone);
}

// Turns libyaml's events into a Tree: open containers collect their
// children's indices on one stack, moved into children_ when they close.
class Builder {
 public:
  Builder(std::string_view text, std::size_t max_nodes,
          const std::function<void(Node)>& on_root)
      : text_(text), max_nodes_(max_nodes), on_root_(on_root) {
    yaml_parser_initialize(&parser_);
    yaml_parser_set_input_string(
        &parser_, reinterpret_cast<const unsigned char*>(text.data()),
        text.size());
    // Room for the nodes of a typical file (a number in a flow list takes
    // over 10 bytes of text, a scalar's copy no more than its text), so
    // the arrays seldom move; pages not written to cost no memory.
    tree_.arena_.reserve(text.size() + 1);
    tree_.items_.reserve(text.size() / 8 + 1);
    tree_.children_.reserve(text.size() / 8 + 1);
  }
  ~Builder() { yaml_parser_delete(&parser_); }
  Builder(const Builder&) = delete;
  Builder& operator=(const Builder&) = delete;

  Tree Build() {
    for (;;) {
      yaml_event_t e;
      if (!yaml_parser_parse(&parser_, &e)) Fail();
      // Frees the event on every path out of this iteration.
      std::unique_ptr<yaml_event_t, void (*)(yaml_event_t*)> hold(
          &e, yaml_event_delete);
      const std::size_t line = e.start_mark.line + 1;
      switch (e.type) {
        case YAML_SCALAR_EVENT:
          Scalar(e, line);
          break;
        case YAML_SEQUENCE_START_EVENT:
          Open(Kind::kSequence, e.data.sequence_start.anchor, line);
          break;
        case YAML_MAPPING_START_EVENT:
          Open(Kind::kMap, e.data.mapping_start.anchor, line);
          break;
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT:
          Close();
          break;
        case YAML_ALIAS_EVENT:
          Alias(e, line);
          break;
        case YAML_DOCUMENT_END_EVENT:  // only the first document, as
        case YAML_STREAM_END_EVENT:    // yaml-cpp's Load reads
          if (tree_.root_ == Node::kNone)
            Add({Kind::kNull, 0, 0}, nullptr, line);
          return std::move(tree_);
        default:
          break;
      }
    }
  }

 private:
  struct Open_ {
    std::uint32_t item;
    std::size_t first_pending;
  };

  [[noreturn]] void Fail() const {
    std::string message = parser_.problem ? parser_.problem : "unknown error";
    if (parser_.context)
      message = std::string(parser_.context) + ", " + message;
    std::size_t line = parser_.problem_mark.line + 1;
    if (parser_.error == YAML_READER_ERROR) {  // a byte offset, no mark
      const std::size_t end = std::min(parser_.problem_offset, text_.size());
      line = 1 + std::count(text_.begin(), text_.begin() + end, '\n');
    }
    throw SyntaxError(message, line);
  }

  void Check(std::size_t size, std::size_t line) const {
    if (size >= std::numeric_limits<std::uint32_t>::max()) {
      throw NodeLimitError("more than 4 GB of nodes", line);
    }
  }

  void Count(std::size_t line) {
    if (++nodes_ > max_nodes_) {
      throw NodeLimitError("more than " + std::to_string(max_nodes_) +
                               " YAML nodes (numbers, strings, lists, maps)",
                           line);
    }
  }

  // A new node as the next child of the open container (or the root).
  std::uint32_t Add(Tree::Item item, const unsigned char* anchor,
                    std::size_t line) {
    Count(line);
    Check(tree_.items_.size(), line);
    const std::uint32_t index = static_cast<std::uint32_t>(tree_.items_.size());
    tree_.items_.push_back(item);
    Attach(index);
    if (anchor) anchors_[reinterpret_cast<const char*>(anchor)] = index;
    return index;
  }

  void Attach(std::uint32_t index) {
    if (open_.empty()) {
      if (tree_.root_ == Node::kNone) {
        tree_.root_ = index;
        if (on_root_) on_root_(tree_.Root());
      }
    } else {
      pending_.push_back(index);
    }
  }

  bool AtMapKey() const {
    return !open_.empty() &&
           tree_.items_[open_.back().item].kind == Kind::kMap &&
           (pending_.size() - open_.back().first_pending) % 2 == 0;
  }

  void Scalar(const yaml_event_t& e, std::size_t line) {
    const auto& s = e.data.scalar;
    const char* value = reinterpret_cast<const char*>(s.value);
    const bool plain = s.style == YAML_PLAIN_SCALAR_STYLE && !s.tag;
    if (plain && AtMapKey() && std::strcmp(value, "<<") == 0) {
      throw SyntaxError("merge keys (<<) are not supported", line);
    }
    // yaml-cpp's null: an untagged plain scalar that is empty or a null
    // word; quoted, the same text is a string.
    if (plain && (s.length == 0 || !std::strcmp(value, "~") ||
                  !std::strcmp(value, "null") || !std::strcmp(value, "Null") ||
                  !std::strcmp(value, "NULL"))) {
      Add({Kind::kNull, 0, 0}, s.anchor, line);
      return;
    }
    Check(tree_.arena_.size() + s.length, line);
    const std::uint32_t at = static_cast<std::uint32_t>(tree_.arena_.size());
    tree_.arena_.append(value, s.length);
    tree_.arena_.push_back('\0');  // for c_str()
    Add({Kind::kScalar, at, static_cast<std::uint32_t>(s.length)}, s.anchor,
        line);
  }

  void Open(Kind kind, const unsigned char* anchor, std::size_t line) {
    const std::uint32_t index = Add({kind, 0, 0}, anchor, line);
    open_.push_back({index, pending_.size()});
  }

  void Close() {
    const Open_ o = open_.back();
    open_.pop_back();
    Tree::Item& item = tree_.items_[o.item];
    item.first = static_cast<std::uint32_t>(tree_.children_.size());
    item.count = static_cast<std::uint32_t>(pending_.size() - o.first_pending);
    tree_.children_.insert(tree_.children_.end(),
                           pending_.begin() + o.first_pending, pending_.end());
    pending_.resize(o.first_pending);
  }

  void Alias(const yaml_event_t& e, std::size_t line) {
    const char* name = reinterpret_cast<const char*>(e.data.alias.anchor);
    const auto it = anchors_.find(name);
    if (it == anchors_.end()) {
      throw SyntaxError("the alias *" + std::string(name) +
                            " names no anchor defined before it",
                        line);
    }
    Count(line);
    Attach(it->second);
  }

  std::string_view text_;
  const std::size_t max_nodes_;
  std::size_t nodes_ = 0;
  const std::function<void(Node)>& on_root_;
  yaml_parser_t parser_;
  Tree tree_;
  std::vector<Open_> open_;
  std::vector<std::uint32_t> pending_;
  std::map<std::string, std::uint32_t> anchors_;
};

Tree Tree::Parse(std::string_view text, std::size_t max_nodes,
                 const std::function<void(Node)>& on_root) {
  return Builder(text, max_nodes, on_root).Build();
}

}  // namespace bladepath::yaml
