// The public-key pieces DDS Security needs, on OpenSSL: ECDSA P-256 keys, CA and identity
// certificates, and S/MIME signatures of the governance and permissions documents (the form
// Fast DDS's Access-Permissions plugin reads: multipart/signed, text/plain content, the
// signer's certificate embedded). Set-up code: an unreadable file throws InputError naming
// it, a failure inside OpenSSL std::runtime_error; nothing here runs in the control loop.
#pragma once

#include <chrono>
#include <memory>
#include <string>

struct evp_pkey_st;
struct x509_st;

namespace helix::security {

// Whole seconds, as certificates and permissions documents keep time. system_clock's own
// time_point counts nanoseconds in 64 bits and ends in 2262, long before a certificate can.
using TimePoint = std::chrono::sys_seconds;
TimePoint current_time();

// The last second a certificate can be valid: X.509's GeneralizedTime ends with year 9999.
inline constexpr TimePoint kLastValidTime{std::chrono::seconds(253402300799)};  // 9999-12-31T23:59:59Z

// t in UTC through strftime's `format` ("%Y-%m-%d" and the like): one helper for the dates
// the keystore writes into documents and prints.
std::string utc_text(TimePoint t, const char* format);

struct Validity {
  TimePoint not_before;
  TimePoint not_after;
};

// The most days of validity from `now` that end by kLastValidTime.
int max_validity_days(TimePoint now = current_time());

// Validity from `now` (less a minute of clock skew between hosts) for `days`. InputError naming
// `field` unless days is 1..max_validity_days(now).
Validity validity_for_days(int days, TimePoint now = current_time(), const std::string& field = "--days");

// A number of days as given on the command line: a decimal integer in the range
// validity_for_days accepts, else InputError naming `field` with the text as given.
int parse_validity_days(const std::string& text, const std::string& field = "--days",
                        TimePoint now = current_time());

// The subject of every helix certificate: O=helix, OU=<unit>, CN=<common_name>.
struct Subject {
  std::string unit;         // "certificate authority", "daemon", "operator", "observer"
  std::string common_name;  // the participant's name
};

class PrivateKey {
 public:
  PrivateKey() = default;
  explicit PrivateKey(evp_pkey_st* key);  // takes ownership
  evp_pkey_st* get() const { return key_.get(); }
  explicit operator bool() const { return key_ != nullptr; }

 private:
  struct Free {
    void operator()(evp_pkey_st* key) const;
  };
  std::unique_ptr<evp_pkey_st, Free> key_;
};

class Certificate {
 public:
  Certificate() = default;
  explicit Certificate(x509_st* certificate);  // takes ownership
  x509_st* get() const { return certificate_.get(); }
  explicit operator bool() const { return certificate_ != nullptr; }

 private:
  struct Free {
    void operator()(x509_st* certificate) const;
  };
  std::unique_ptr<x509_st, Free> certificate_;
};

// A fresh ECDSA key on prime256v1 (the curve Fast DDS 2.9.1's PKI-DH signs with).
PrivateKey generate_key();

// A self-signed CA: basicConstraints CA:TRUE, keyUsage digitalSignature and keyCertSign.
Certificate make_ca_certificate(const PrivateKey& key, const Subject& subject,
                                const Validity& validity);

// A participant's identity (or a signer's) certificate issued by `ca`: CA:FALSE, keyUsage
// digitalSignature, a random 127-bit serial.
Certificate issue_certificate(const Certificate& ca, const PrivateKey& ca_key,
                              const PrivateKey& subject_key, const Subject& subject,
                              const Validity& validity);

std::string to_pem(const PrivateKey& key);  // PKCS#8, unencrypted: the file is mode 0600
std::string to_pem(const Certificate& certificate);

// From PEM files; InputError(file) when unreadable or not that kind of object, and for a key
// whose private and public halves are not one key pair (EVP_PKEY_check).
PrivateKey read_private_key(const std::string& file);
Certificate read_certificate(const std::string& file);

// The subject as RFC 2253 text ("CN=op,OU=operator,O=helix"): what a permissions grant's
// subject_name must say, and how Fast DDS prints the certificate's subject to compare.
std::string subject_text(const Certificate& certificate);
// One entry of the subject (e.g. "OU"), empty if absent.
std::string subject_entry(const Certificate& certificate, const char* short_name);
TimePoint not_after(const Certificate& certificate);
bool same_certificate(const Certificate& a, const Certificate& b);
bool key_matches(const Certificate& certificate, const PrivateKey& key);

// Empty when `certificate` chains to `ca` and is valid at `at`; else OpenSSL's reason
// ("certificate has expired", "unable to get local issuer certificate", ...).
std::string verification_problem(const Certificate& certificate, const Certificate& ca,
                                 TimePoint at = current_time());

// S/MIME (multipart/signed, SHA-256, detached, text/plain) of `text`, signed by `signer`.
std::string smime_sign(const std::string& text, const Certificate& signer, const PrivateKey& key);

struct SignedDocument {
  std::string problem;       // empty when the signature verifies
  std::string content;       // the signed text (without the text/plain header)
  Certificate signer;        // the certificate embedded in the signature, when readable
};

// Verifies an S/MIME document against `trusted` the way Fast DDS does (the signature, and the
// signer's chain to the trusted certificate); the caller may also require the signer to be
// `trusted` itself (SignedDocument::signer).
SignedDocument smime_verify(const std::string& smime, const Certificate& trusted);

}  // namespace helix::security
