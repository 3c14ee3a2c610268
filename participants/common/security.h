#ifndef EVOLOOP_PARTICIPANTS_COMMON_SECURITY_H_
#define EVOLOOP_PARTICIPANTS_COMMON_SECURITY_H_

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "participants/common/options.h"

namespace evoloop::dds {

// The files of one role in a launch_scripts/make-certs folder (absolute paths).
struct SecurityFiles {
  std::string ca;           // identity CA and permissions CA
  std::string governance;   // signed governance document
  std::string certificate;  // the role's identity
  std::string private_key;
  std::string permissions;  // the role's signed permissions document
};

// The paths for options.role in options.dir; no file is read.
SecurityFiles SecurityFilesFor(const SecurityOptions& options);

// Checks what Fast DDS would otherwise refuse with a cascade of log lines: every file exists
// and parses, the certificate chains to the CA and is valid now, the key is the certificate's,
// and both documents carry the CA's signature. Throws dds::Error naming the file and the reason.
void CheckSecurityFiles(const SecurityFiles& files);

// Turns on authentication (PKI-DH), access control (Access-Permissions) and encryption
// (AES-GCM-GMAC) with these files.
void AddSecurityProperties(const SecurityFiles& files,
                           eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace evoloop::dds

#endif  // EVOLOOP_PARTICIPANTS_COMMON_SECURITY_H_
