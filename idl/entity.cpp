#include "idl/entity.h"

namespace canyon {

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

void Entity::reset() {
  if (handle_ > 0) (void)dds_delete(handle_);
  handle_ = 0;
}

}  // namespace canyon
