#include "participants/common/security.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <filesystem>
#include <memory>

#include "participants/common/errors.h"

namespace evoloop::dds {
namespace {

namespace fs = std::filesystem;

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

const char kHint[] = " (make the set again with launch_scripts/make-certs --out DIR)";

Bio Open(const std::string& path) {
  if (!fs::is_regular_file(path)) {
    throw Error("DDS-Security file '" + path + "' does not exist" + kHint);
  }
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) throw Error("cannot read DDS-Security file '" + path + "'");
  return bio;
}

X509Ptr ReadCertificate(const std::string& path) {
  Bio bio = Open(path);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  ERR_clear_error();
  if (!cert) throw Error("'" + path + "' is not a PEM certificate" + kHint);
  return cert;
}

void CheckSignedDocument(X509_STORE* ca, const std::string& path) {
  Bio bio = Open(path);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content));
  Bio content_owner(content);
  Bio out(BIO_new(BIO_s_mem()));
  // As Fast DDS verifies it (Access-Permissions): S/MIME text, signer chained to the CA.
  const bool ok =
      p7 && out && PKCS7_verify(p7.get(), nullptr, ca, content, out.get(), PKCS7_TEXT) == 1;
  ERR_clear_error();
  if (!ok) {
    throw Error("'" + path + "' is not an S/MIME document signed by this set's CA" + kHint);
  }
}

}  // namespace

SecurityFiles SecurityFilesFor(const SecurityOptions& options) {
  const fs::path dir = fs::absolute(options.dir);
  const fs::path role = dir / options.role;
  return {(dir / "ca.cert.pem").string(), (dir / "governance.p7s").string(),
          (role / "cert.pem").string(), (role / "key.pem").string(),
          (role / "permissions.p7s").string()};
}

void CheckSecurityFiles(const SecurityFiles& files) {
  const X509Ptr ca = ReadCertificate(files.ca);
  const X509Ptr cert = ReadCertificate(files.certificate);
  Store store(X509_STORE_new());
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!store || !ctx || X509_STORE_add_cert(store.get(), ca.get()) != 1 ||
      X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1) {
    throw Error("cannot set up certificate verification (OpenSSL)");
  }
  if (X509_verify_cert(ctx.get()) != 1) {
    const int error = X509_STORE_CTX_get_error(ctx.get());
    ERR_clear_error();
    throw Error("certificate '" + files.certificate + "' is not valid with CA '" + files.ca +
                "': " + X509_verify_cert_error_string(error));
  }

  Bio key_bio = Open(files.private_key);
  // An empty password callback: an encrypted key fails here instead of prompting.
  Key key(PEM_read_bio_PrivateKey(
      key_bio.get(), nullptr, [](char*, int, int, void*) { return 0; }, nullptr));
  ERR_clear_error();
  if (!key) {
    throw Error("'" + files.private_key + "' is not an unencrypted PEM private key" + kHint);
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    throw Error("private key '" + files.private_key + "' does not belong to certificate '" +
                files.certificate + "'");
  }

  CheckSignedDocument(store.get(), files.governance);
  CheckSignedDocument(store.get(), files.permissions);
}

void AddSecurityProperties(const SecurityFiles& files,
                           eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& properties = qos.properties().properties();
  const auto add = [&properties](const std::string& name, const std::string& value) {
    properties.emplace_back(name, value);
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add(auth + "identity_ca", "file://" + files.ca);
  add(auth + "identity_certificate", "file://" + files.certificate);
  add(auth + "private_key", "file://" + files.private_key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add(access + "permissions_ca", "file://" + files.ca);
  add(access + "governance", "file://" + files.governance);
  add(access + "permissions", "file://" + files.permissions);
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace evoloop::dds
