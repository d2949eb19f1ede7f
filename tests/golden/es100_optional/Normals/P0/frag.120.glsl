#version 120

varying vec3 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4((v_TEXCOORD0 * 0.5) + vec3(0.5), 1.0);
}

