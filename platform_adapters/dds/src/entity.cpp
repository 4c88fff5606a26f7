#include "intentnav/dds/entity.h"

#include <utility>

namespace intentnav::dds {

Entity::~Entity() { Reset(); }

Entity::Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) Reset(std::exchange(other.handle_, 0));
  return *this;
}

void Entity::Reset(dds_entity_t handle) {
  // Deleting may fail when the participant went first (it deletes its children); that is
  // harmless, the handle is gone either way.
  if (handle_ > 0) (void)dds_delete(handle_);
  handle_ = handle;
}

}  // namespace intentnav::dds
