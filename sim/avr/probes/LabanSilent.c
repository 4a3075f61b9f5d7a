/**
 * @file LabanSilent.c
 * @brief A program that runs but never announces a mailbox (the runner must say so).
 */
int main(void) {
    for (;;) {
        __asm__ __volatile__("");
    }
}
