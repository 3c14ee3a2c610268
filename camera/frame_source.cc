#include "camera/frame_source.h"

#include <stdexcept>

#include "camera/image_folder_source.h"
#include "camera/tum_source.h"

namespace evoloop::camera {

std::unique_ptr<FrameSource> OpenSource(const std::string& spec, const SourceOptions& options) {
  const size_t colon = spec.find(':');
  if (colon == std::string::npos) {
    throw std::runtime_error("frame source '" + spec +
                             "' is not BACKEND:DIR (tum:DIR or images:DIR)");
  }
  const std::string backend = spec.substr(0, colon);
  const std::string dir = spec.substr(colon + 1);
  if ((backend == "tum" || backend == "images") && dir.empty()) {
    throw std::runtime_error("frame source '" + spec + "' names no folder (" + backend + ":DIR)");
  }
  if (backend == "tum") return std::make_unique<TumSource>(dir, options);
  if (backend == "images") return std::make_unique<ImageFolderSource>(dir, options);
  throw std::runtime_error("frame source '" + spec + "': unknown backend '" + backend +
                           "' (known: tum, images)");
}

}  // namespace evoloop::camera
