// CURVE key pairs (ZeroMQ's Curve25519 keys in Z85 text) and the files that hold them.
//
// A key pair file (NAME.key, mode 0600) holds both keys and is the one secret a process needs;
// a public key file (NAME.pub) is what its peers are given. Both are short text files:
//
//   # arches CURVE key pair "store": keep this file secret
//   public = rq:rM>}U?@Lns47E1%kR.o@n%FcmmsL/@{H8]yf7
//   secret = JTKVSB%%)wK0E.X)V>+}o?pNmC{O&4W4b!Ni{Lh6
//
// Blank lines and lines starting with '#' are ignored; anything else is an error.
#pragma once

#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

namespace arches::transport {

struct CurveKeyPair {
  std::string public_key;  // Z85, 40 characters
  std::string secret_key;  // Z85, 40 characters
};

// A security setting that cannot be honoured (keys missing for an endpoint, contradictory
// options): a usage error, reported before any socket opens.
struct SecurityError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// A key file that is missing, unreadable or malformed; the message names the file and the line.
struct KeyError : SecurityError {
  using SecurityError::SecurityError;
};

// True when the linked libzmq was built with CURVE (libsodium); Debian's is.
bool curveAvailable();

CurveKeyPair generateKeyPair();

// Writes DIR/NAME.key (both keys, mode 0600) and DIR/NAME.pub, creating DIR. Refuses to replace
// an existing file unless `overwrite`: a replaced key locks out every peer that trusted the old one.
struct KeyFiles {
  std::filesystem::path pair;
  std::filesystem::path public_key;
};
KeyFiles writeKeyPair(const CurveKeyPair& keys, const std::filesystem::path& dir, const std::string& name,
                      bool overwrite);

// A key pair file; checks that the public key is the one the secret key gives.
CurveKeyPair readKeyPair(const std::filesystem::path& file);
// The public key of a .pub file (or of a key pair file).
std::string readPublicKey(const std::filesystem::path& file);
// Every public key a file, or every *.pub file of a directory, holds. Empty is an error: a
// server that admits nobody is a misconfiguration, not a policy.
std::set<std::string> readAllowList(const std::filesystem::path& file_or_dir);

// 40 characters of the Z85 alphabet that decode to 32 bytes.
bool isZ85Key(const std::string& text);
// The Z85 text of a 32-byte binary key.
std::string z85FromBinary(const std::string& binary32);
// A short, loggable form of a public key (its first 8 characters).
inline std::string keyFingerprint(const std::string& z85) { return z85.substr(0, 8) + "…"; }

}  // namespace arches::transport
