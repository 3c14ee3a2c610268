#ifndef EVOLOOP_PARTICIPANTS_COMMON_ERRORS_H_
#define EVOLOOP_PARTICIPANTS_COMMON_ERRORS_H_

#include <stdexcept>

namespace evoloop::dds {

// A DDS set-up problem the user can fix (bad domain id, missing profile, ...). Its message is a
// complete sentence shown to the user as one line.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace evoloop::dds

#endif  // EVOLOOP_PARTICIPANTS_COMMON_ERRORS_H_
