// Entity: owns one Cyclone DDS entity handle (topic, reader, writer) and deletes it, with
// its children, on destruction. Move-only.
#pragma once

#include <dds/dds.h>

namespace intentnav::dds {

class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  ~Entity();
  Entity(Entity&& other) noexcept;
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return handle_; }
  bool valid() const { return handle_ > 0; }
  void Reset(dds_entity_t handle = 0);

 private:
  dds_entity_t handle_ = 0;
};

}  // namespace intentnav::dds
