#pragma once
// Entity: sole owner of one Cyclone DDS entity handle; dds_delete() on destruction. Move-only.
// Deleting an entity deletes its children too (a participant its topics, readers, writers), so an
// Entity outliving its parent is harmless: its own delete then finds nothing to delete.
#include <dds/dds.h>

namespace canyon {

class Entity {
 public:
  Entity() = default;
  // Takes ownership of a valid handle (> 0); callers check creation results with checkDds first.
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity() { reset(); }

  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  // Deletes the entity now (no-op when empty). Errors are ignored: this runs in destructors, and
  // the only expected one is "already deleted" through a deleted parent.
  void reset();

 private:
  dds_entity_t handle_ = 0;
};

}  // namespace canyon
