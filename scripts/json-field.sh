# json_field KEY FILE: the value of the first line of FILE that is
# "KEY": VALUE (a JSON file as swim writes it, a key a line; a string's
# quotes dropped). Sourced by the bench and test scripts that read a
# summary.json; a key deeper in the file is found as well.
json_field() { sed -n "s/^[[:space:]]*\"$1\":[[:space:]]*\"*\([^,\"]*\)\"*,*$/\1/p" "$2" | head -1; }
