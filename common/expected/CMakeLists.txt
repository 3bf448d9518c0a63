# The one way to say "failed, and why": Failure (a ReplyStatus code and a reason) and Expected<T>.
# Header-only; algorithm libraries use it without DDS (ReplyStatus comes from the generated types).
add_library(agdds_expected INTERFACE)
target_include_directories(agdds_expected INTERFACE include)
target_link_libraries(agdds_expected INTERFACE agdds_msgs)
