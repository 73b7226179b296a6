#!/bin/sh
# A private CA and a certificate for the supervisor's host, for the TLS configs here.
#   sh make-certs.sh SUPERVISOR_HOST [OUT_DIR]    (OUT_DIR defaults to ./certs)
set -eu
host=${1:?usage: make-certs.sh SUPERVISOR_HOST [OUT_DIR]}
out=${2:-certs}
mkdir -p "$out"
openssl req -x509 -newkey rsa:2048 -nodes -days 3650 -subj "/CN=zenbots CA" \
    -keyout "$out/ca.key" -out "$out/ca.crt" 2>/dev/null
openssl req -newkey rsa:2048 -nodes -subj "/CN=$host" \
    -keyout "$out/supervisor.key" -out "$out/supervisor.csr" 2>/dev/null
case $host in
    *[!0-9.]*) san="DNS:$host" ;;
    *) san="IP:$host" ;;
esac
printf "subjectAltName=%s\n" "$san" > "$out/san.cnf"
openssl x509 -req -in "$out/supervisor.csr" -CA "$out/ca.crt" -CAkey "$out/ca.key" \
    -CAcreateserial -days 3650 -extfile "$out/san.cnf" -out "$out/supervisor.crt" 2>/dev/null
rm -f "$out/supervisor.csr" "$out/san.cnf" "$out/ca.srl"
echo "wrote $out/ca.crt (copy to every robot), $out/supervisor.crt and .key (supervisor only)"
