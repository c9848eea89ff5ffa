#pragma once
/// The one cache of preprocessed spaces (CSO spaces, EP spaces, the rotation mode's
/// worlds, slices and rotation points): values shared by key, with the key, the lock and
/// the eviction stated here once.
///
/// - Key: compared exactly (operator==; with Capacity > 1 also operator<, the entries
///   being a std::map). Keys hold everything the value depends on.
/// - Lock: one mutex per cache, held only to look up and to insert; a missing value is
///   built outside it, so a long build does not hold up lookups of other keys. Two
///   threads missing the same key both build it; the first insertion is kept and
///   returned to both.
/// - Eviction: at most Capacity entries; inserting into a full cache first drops every
///   entry (Capacity 1: the last value replaces the one before). Values stay alive while
///   a caller holds them.

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>

namespace freeway::planner {

template <class Key, class Value, std::size_t Capacity = 1>
class SpaceCache {
  static_assert(Capacity >= 1);

 public:
  using Ptr = std::shared_ptr<Value>;  ///< Value may be const-qualified

  /// The value cached for `key`, else nullptr.
  Ptr find(const Key& key) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return find_locked(key);
  }

  /// The value cached for `key`, else make() (returning a Ptr) called now, outside the
  /// lock, and its result cached; a null result is returned but not cached.
  template <class Make>
  Ptr get(const Key& key, Make&& make) {
    if (Ptr hit = find(key)) return hit;
    Ptr made = make();
    if (!made) return made;
    std::lock_guard<std::mutex> lock(mutex_);
    if (Ptr raced = find_locked(key)) return raced;
    insert_locked(key, made);
    return made;
  }

 private:
  Ptr find_locked(const Key& key) const {
    if constexpr (Capacity == 1) {
      return last_ && last_->first == key ? last_->second : nullptr;
    } else {
      const auto it = entries_.find(key);
      return it != entries_.end() ? it->second : nullptr;
    }
  }
  void insert_locked(const Key& key, Ptr value) {
    if constexpr (Capacity == 1) {
      last_.emplace(key, std::move(value));
    } else {
      if (entries_.size() >= Capacity) entries_.clear();
      entries_.emplace(key, std::move(value));
    }
  }

  mutable std::mutex mutex_;
  std::optional<std::pair<Key, Ptr>> last_;  // Capacity 1
  std::map<Key, Ptr> entries_;               // Capacity > 1
};

}  // namespace freeway::planner
