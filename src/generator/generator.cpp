#include "generator/generator.hpp"

namespace tandem::gen {

std::unique_ptr<Generator> make_leader_follower(const SceneModel& scene, CollisionWorld* world,
                                                const ObjectReference* reference);
std::unique_ptr<Generator> make_centralized(const SceneModel& scene, CollisionWorld* world,
                                            const ObjectReference* reference);

std::unique_ptr<Generator> make_generator(const SceneModel& scene, CollisionWorld* world,
                                          const ObjectReference* reference) {
  if (scene.generator.method == Method::kLeaderFollower) return make_leader_follower(scene, world, reference);
  return make_centralized(scene, world, reference);
}

}  // namespace tandem::gen
