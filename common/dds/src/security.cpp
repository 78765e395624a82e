#include "nr5g/dds/security.hpp"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include "nr5g/dds/participant.hpp"

namespace nr5g::dds {

namespace {

std::string readable(const std::string& path, const std::string& what, const std::string& identity) {
  std::ifstream f(path);
  if (!f)
    throw DdsError("DDS-Security: cannot read the " + what + " of identity '" + identity + "': " + path +
                   (std::filesystem::exists(path) ? " (not readable)" : " (no such file)") +
                   "; create it with ./nr5g security init DIR (docs/deploy.md, \"DDS-Security\")");
  return path;
}

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unknown OpenSSL error";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

template <class T, void (*F)(T*)>
struct Free {
  void operator()(T* p) const { F(p); }
};
using BioPtr = std::unique_ptr<BIO, Free<BIO, BIO_free_all>>;
using X509Ptr = std::unique_ptr<X509, Free<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Free<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Free<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Free<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Free<PKCS7, PKCS7_free>>;

X509Ptr read_cert(const std::string& path) {
  BioPtr b(BIO_new_file(path.c_str(), "r"));
  return X509Ptr(b ? PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr) : nullptr);
}

/// Verifies an S/MIME document against the CA; returns the signed content or an error.
bool verify_smime(const std::string& path, X509_STORE* store, std::string& content, std::string& err) {
  BioPtr in(BIO_new_file(path.c_str(), "r"));
  BIO* indata = nullptr;
  Pkcs7Ptr p7(in ? SMIME_read_PKCS7(in.get(), &indata) : nullptr);
  BioPtr indata_owner(indata);
  if (!p7) {
    err = "not an S/MIME signed document (" + openssl_error() + ")";
    return false;
  }
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, indata, out.get(), PKCS7_TEXT) != 1) {
    err = "the S/MIME signature does not verify against the CA (tampered, or signed by another CA: " + openssl_error() +
          ")";
    return false;
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  content.assign(data, static_cast<std::size_t>(n));
  return true;
}

std::string tag(const std::string& xml, const std::string& name) {
  const auto a = xml.find("<" + name + ">");
  const auto b = xml.find("</" + name + ">");
  if (a == std::string::npos || b == std::string::npos || b < a) return "";
  return xml.substr(a + name.size() + 2, b - a - name.size() - 2);
}

/// "2026-12-18T10:00:00" (UTC) → time_t, or -1.
std::time_t parse_utc(const std::string& s) {
  std::tm tm{};
  std::istringstream is(s);
  is >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (is.fail()) return -1;
  return timegm(&tm);
}

}  // namespace

SecurityFiles security_files(const std::string& dir_in, const std::string& identity) {
  const std::string dir = std::filesystem::absolute(dir_in).lexically_normal().string();
  if (!std::filesystem::is_directory(dir))
    throw DdsError("DDS-Security: the security directory " + dir +
                   " does not exist (NR5G_SECURITY_DIR; create it with ./nr5g security init " + dir_in + ")");
  SecurityFiles f;
  f.identity = identity;
  f.ca = readable(dir + "/ca.pem", "CA certificate", identity);
  f.governance = readable(dir + "/governance.p7s", "signed governance", identity);
  f.certificate = readable(dir + "/" + identity + "/cert.pem", "identity certificate", identity);
  f.private_key = readable(dir + "/" + identity + "/key.pem", "private key", identity);
  f.permissions = readable(dir + "/" + identity + "/permissions.p7s", "signed permissions", identity);
  return f;
}

void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& f) {
  auto& p = qos.properties().properties();
  const auto add = [&p](const char* name, const std::string& value) { p.emplace_back(name, value); };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.ca);
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  add("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.ca);
  add("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  add("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

std::string diagnose_security(const SecurityFiles& f) {
  X509Ptr ca = read_cert(f.ca);
  if (!ca) return f.ca + ": not a PEM certificate (" + openssl_error() + ")";
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());

  X509Ptr cert = read_cert(f.certificate);
  if (!cert) return f.certificate + ": not a PEM certificate (" + openssl_error() + ")";
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int e = X509_STORE_CTX_get_error(ctx.get());
    return f.certificate + ": " + X509_verify_cert_error_string(e) + " (X509 verify error " + std::to_string(e) +
           ", against " + f.ca + ")";
  }
  {
    BioPtr b(BIO_new_file(f.private_key.c_str(), "r"));
    KeyPtr key(b ? PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!key) return f.private_key + ": not a PEM private key (" + openssl_error() + ")";
    if (X509_check_private_key(cert.get(), key.get()) != 1) return f.private_key + ": not the key of " + f.certificate;
  }
  std::string gov, perm, err;
  if (!verify_smime(f.governance, store.get(), gov, err)) return f.governance + ": " + err;
  if (!verify_smime(f.permissions, store.get(), perm, err)) return f.permissions + ": " + err;
  char subject[512];
  X509_NAME_oneline(X509_get_subject_name(cert.get()), subject, sizeof subject);
  const std::string nb = tag(perm, "not_before"), na = tag(perm, "not_after");
  const std::time_t now = std::time(nullptr), tb = parse_utc(nb), ta = parse_utc(na);
  if (tb < 0 || ta < 0)
    return f.permissions + ": no readable <validity> (not_before '" + nb + "', not_after '" + na + "')";
  if (now < tb) return f.permissions + ": not valid before " + nb + " UTC";
  if (now > ta) return f.permissions + ": expired at " + na + " UTC";
  if (perm.find("<grant name=\"" + f.identity + "\">") == std::string::npos)
    return f.permissions + ": has no grant for identity '" + f.identity + "' (subject " + subject + ")";
  return "";
}

}  // namespace nr5g::dds
